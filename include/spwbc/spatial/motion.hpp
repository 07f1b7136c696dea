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
inline Motion crossMotion(const Motion& m1, const Motion& m2) {
  Motion r;
  r.head<3>() = m1.head<3>().cross(m2.head<3>());
  r.tail<3>() = m1.head<3>().cross(m2.tail<3>()) + m1.tail<3>().cross(m2.head<3>());
  return r;
}

/// Force cross product m ×* f = [w × n + v × f; w × f]   (Featherstone crf(m) f = -crm(m)ᵀ f).
inline Force crossForce(const Motion& m, const Force& f) {
  Force r;
  r.head<3>() = m.head<3>().cross(f.head<3>()) + m.tail<3>().cross(f.tail<3>());
  r.tail<3>() = m.head<3>().cross(f.tail<3>());
  return r;
}

}  // namespace spwbc
