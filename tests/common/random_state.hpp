#pragma once
// Random states and exact configuration flows shared by the dynamics, loop and WBC tests.
#include <random>

#include "spwbc/model/configuration.hpp"
#include "test_utils.hpp"

namespace spwbc::test {

/// Uniform random vector in [-s, s]^N from a fixed-seed engine (Eigen's Random() is not seeded here).
template <int N, class URBG>
Vec<N> randomVector(URBG& rng, Scalar s = 1.0) {
  std::uniform_real_distribution<Scalar> u(-s, s);
  Vec<N> x;
  for (int k = 0; k < N; ++k) x[k] = u(rng);
  return x;
}

/// SO(3) left Jacobian J_l(φ) = I + (1-cos θ)/θ² [φ]x + (θ - sin θ)/θ³ [φ]x².
inline Matrix3 so3LeftJacobian(const Vector3& phi) {
  const Scalar t = phi.norm();
  const Matrix3 K = skew(phi);
  if (t < 1e-6) return Matrix3::Identity() + 0.5 * K + K * K / 6.0;
  return Matrix3::Identity() + (1 - std::cos(t)) / (t * t) * K + (t - std::sin(t)) / (t * t * t) * K * K;
}

/// Exact flow of q̇ = v with constant v for time t (the curve along which v̇ = 0): joint-wise
/// integrate(q, t v), except for the free-flyer, whose body-frame twist moves the position along
/// R(s) v_lin: p(t) = p + R J_l(t ω) t v_lin.
template <class Tree>
Vec<Tree::NQ> flow(const Model<Tree>& model, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v, Scalar t) {
  Vec<Tree::NQ> out;
  const Vec<Tree::NV> tv = t * v;
  integrate(model, q, tv, out);
  if constexpr (Tree::NV_BASE == 6) {
    const Quaternion quat(q[6], q[3], q[4], q[5]);
    out.template head<3>() = q.template head<3>() + quat.normalized().toRotationMatrix() *
                                                          (so3LeftJacobian(tv.template head<3>()) * tv.template segment<3>(3));
  }
  return out;
}

}  // namespace spwbc::test
