#pragma once
/// @file rnea.hpp
/// Recursive Newton-Euler inverse dynamics (Featherstone Table 5.1):  τ = H(q) v̇ + C(q, v) + g(q),
/// the left-hand side of the equations of motion (eq. 9). Gravity enters as a fictitious root
/// acceleration a_0 = -g.
///   forward:  v_i, a_i as in forwardKinematics;   f_i = I_i a_i + v_i ×* I_i v_i
///   backward: τ_i = S_iᵀ f_i;   f_λ(i) += λ(i)X*_i f_i
/// Updates data.liMi, data.v, data.a_gf, data.f (not data.oMi: call forwardKinematics for poses).
#include "spwbc/algorithms/kinematics.hpp"

namespace spwbc {

namespace detail {
/// Backward step of the RNEA for body i: τ_i = S_iᵀ f_i;  f_λ(i) += λ(i)X*_i f_i.
template <class Tree, int i, class Out>
SPWBC_INLINE void rneaBackwardStep(const Model<Tree>& model, Data<Tree>& data, Out& tau) {
  using J = typename Tree::template JointAt<i>;
  constexpr int p = Tree::parents[i];
  if constexpr (J::NV > 0) tau.template segment<J::NV>(Tree::idx_v[i]) = J::projectForce(model.axis[i], data.f[i]);
  if constexpr (p >= 0)
    data.f[p] += childActForce<J>(data.liMi[i], isIdentityRotation(model.jointPlacement[i].R), data.f[i]);
}

/// Net force of a body, f = I a + v ×* I v (Newton-Euler, body frame).
SPWBC_INLINE Force bodyForce(const Inertia& Y, const Motion& v, const Motion& a) {
  return Y * a + crossForce(v, Y * v);
}

template <bool WithVelocity, bool WithAcceleration, class Tree, class Out>
void rneaImpl(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>* v,
              const Vec<Tree::NV>* a, Out& tau) {
  Motion a0 = Motion::Zero();
  a0.tail<3>() = -model.gravity;
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    constexpr int p = Tree::parents[i];
    detail::fkPlacement<Tree, i, false>(model, data, q);
    const bool plain = isIdentityRotation(model.jointPlacement[i].R);
    Motion vi = Motion::Zero(), ai;
    if constexpr (p >= 0) {
      if constexpr (WithVelocity) vi = childActInvMotion<J>(data.liMi[i], plain, data.v[p]);
      ai = childActInvMotion<J>(data.liMi[i], plain, data.a_gf[p]);
    } else {
      ai = childActInvMotion<J>(data.liMi[i], plain, a0);
    }
    if constexpr (J::NV > 0) {
      if constexpr (WithVelocity) addJointMotion<J>(model.axis[i], v->template segment<J::NV>(Tree::idx_v[i]), vi, ai);
      if constexpr (WithAcceleration)
        addJointAcceleration<J>(model.axis[i], a->template segment<J::NV>(Tree::idx_v[i]), ai);
    }
    data.v[i] = vi;
    data.a_gf[i] = ai;
    if constexpr (WithVelocity)
      data.f[i] = bodyForce(model.inertia[i], vi, ai);
    else
      data.f[i] = model.inertia[i] * ai;
  });
  staticForReverse<Tree::NB>([&](auto I) { rneaBackwardStep<Tree, I>(model, data, tau); });
}
}  // namespace detail

/// τ = H v̇ + C + g  (eq. 9, left-hand side). Result in data.tau.
template <class Tree>
const Vec<Tree::NV>& rnea(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v,
                          const Vec<Tree::NV>& a) {
  detail::rneaImpl<true, true>(model, data, q, &v, &a, data.tau);
  return data.tau;
}

/// C(q, v) + g(q), the non-linear effects (RNEA at v̇ = 0). Result in data.nle.
template <class Tree>
const Vec<Tree::NV>& nonLinearEffects(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q,
                                      const Vec<Tree::NV>& v) {
  detail::rneaImpl<true, false>(model, data, q, &v, nullptr, data.nle);
  return data.nle;
}

/// g(q), the generalized gravity (RNEA at v = v̇ = 0). Result in data.g.
template <class Tree>
const Vec<Tree::NV>& computeGeneralizedGravity(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  detail::rneaImpl<false, false>(model, data, q, nullptr, nullptr, data.g);
  return data.g;
}

}  // namespace spwbc
