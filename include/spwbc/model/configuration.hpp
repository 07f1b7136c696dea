#pragma once
/// @file configuration.hpp
/// Lie-group operations on whole configurations: neutral, normalize, integrate (q ⊕ v),
/// difference (q1 ⊖ q0) and random configurations within limits. difference(q, integrate(q, v)) == v.
#include <cmath>
#include <numbers>
#include <random>

#include "spwbc/model/model.hpp"

namespace spwbc {

/// The neutral configuration (zero angles, identity quaternions, base at the origin).
template <class Tree>
void neutral(const Model<Tree>&, Vec<Tree::NQ>& q) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    if constexpr (J::NQ > 0) J::neutral(q.template segment<J::NQ>(Tree::idx_q[i]));
  });
}

template <class Tree>
Vec<Tree::NQ> neutral(const Model<Tree>& model) {
  Vec<Tree::NQ> q;
  neutral(model, q);
  return q;
}

/// Normalise every quaternion of q in place.
template <class Tree>
void normalize(const Model<Tree>&, Vec<Tree::NQ>& q) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    if constexpr (J::NQ > 0) J::normalize(q.template segment<J::NQ>(Tree::idx_q[i]));
  });
}

/// out = q ⊕ v (joint-wise; quaternions by body-frame exponential). out may alias q.
template <class Tree>
void integrate(const Model<Tree>&, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v, Vec<Tree::NQ>& out) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    if constexpr (J::NQ > 0)
      J::integrate(q.template segment<J::NQ>(Tree::idx_q[i]), v.template segment<J::NV>(Tree::idx_v[i]),
                   out.template segment<J::NQ>(Tree::idx_q[i]));
  });
}

/// v = q1 ⊖ q0, the tangent vector with q0 ⊕ v == q1.
template <class Tree>
void difference(const Model<Tree>&, const Vec<Tree::NQ>& q0, const Vec<Tree::NQ>& q1, Vec<Tree::NV>& v) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    if constexpr (J::NV > 0)
      J::difference(q0.template segment<J::NQ>(Tree::idx_q[i]), q1.template segment<J::NQ>(Tree::idx_q[i]),
                    v.template segment<J::NV>(Tree::idx_v[i]));
  });
}

/// A random configuration: revolute joints uniform within their limits (within ±π where the limits
/// are wider), quaternions uniform on SO(3), base position uniform within its limits (±1 m where
/// the limits are wider).
template <class Tree, class URBG>
void randomConfiguration(const Model<Tree>& model, URBG& rng, Vec<Tree::NQ>& q) {
  std::uniform_real_distribution<Scalar> u01(0.0, 1.0);
  auto uniformQuat = [&](auto seg) {
    // Shoemake's method: uniform on the unit 3-sphere.
    const Scalar u1 = u01(rng), u2 = u01(rng) * 2 * std::numbers::pi, u3 = u01(rng) * 2 * std::numbers::pi;
    const Scalar a = std::sqrt(1 - u1), b = std::sqrt(u1);
    seg << a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3);
  };
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    constexpr int iq = Tree::idx_q[i];
    if constexpr (J::kind == JointKind::Revolute) {
      const Scalar lo = std::max(model.lowerPositionLimit[iq], -std::numbers::pi);
      const Scalar hi = std::min(model.upperPositionLimit[iq], std::numbers::pi);
      q[iq] = lo + (hi - lo) * u01(rng);
    } else if constexpr (J::kind == JointKind::Spherical) {
      uniformQuat(q.template segment<4>(iq));
    } else if constexpr (J::kind == JointKind::FreeFlyer) {
      for (int k = 0; k < 3; ++k) {
        const Scalar lo = std::max(model.lowerPositionLimit[iq + k], Scalar(-1));
        const Scalar hi = std::min(model.upperPositionLimit[iq + k], Scalar(1));
        q[iq + k] = lo + (hi - lo) * u01(rng);
      }
      uniformQuat(q.template segment<4>(iq + 3));
    }
  });
}

}  // namespace spwbc
