#pragma once
/// @file motion.hpp
/// Spatial motion and force vectors (Featherstone). Order everywhere in spwbc: [angular; linear].
///   motion m = [omega; v]  (v: velocity of the point at the frame origin)
///   force  f = [n; f]      (n: moment about the frame origin)
#include "spwbc/config.hpp"

namespace spwbc {

using Motion = Vector6;  ///< [omega; v]
using Force = Vector6;   ///< [n; f]

inline auto angular(Vector6& x) { return x.template head<3>(); }
inline auto linear(Vector6& x) { return x.template tail<3>(); }
inline auto angular(const Vector6& x) { return x.template head<3>(); }
inline auto linear(const Vector6& x) { return x.template tail<3>(); }

/// Motion cross product m1 ×m2 = [w1 × w2; w1 × v2 + v1 × w2]   (Featherstone crm(m1) m2).
SPWBC_KERNEL_INLINE Motion crossMotion(const Motion& a, const Motion& b) {
  Motion r;
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
  r[3] = a[1] * b[5] - a[2] * b[4] + a[4] * b[2] - a[5] * b[1];
  r[4] = a[2] * b[3] - a[0] * b[5] + a[5] * b[0] - a[3] * b[2];
  r[5] = a[0] * b[4] - a[1] * b[3] + a[3] * b[1] - a[4] * b[0];
  return r;
}

/// Force cross product m ×* f = [w × n + v × f; w × f]   (Featherstone crf(m) f = -crm(m)ᵀ f).
SPWBC_KERNEL_INLINE Force crossForce(const Motion& a, const Force& f) {
  Force r;
  r[0] = a[1] * f[2] - a[2] * f[1] + a[4] * f[5] - a[5] * f[4];
  r[1] = a[2] * f[0] - a[0] * f[2] + a[5] * f[3] - a[3] * f[5];
  r[2] = a[0] * f[1] - a[1] * f[0] + a[3] * f[4] - a[4] * f[3];
  r[3] = a[1] * f[5] - a[2] * f[4];
  r[4] = a[2] * f[3] - a[0] * f[5];
  r[5] = a[0] * f[4] - a[1] * f[3];
  return r;
}

}  // namespace spwbc
