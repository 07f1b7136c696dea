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
/// Backward step of the RNEA for body i (joint type J): τ_i = S_iᵀ f_i;  f_λ(i) += λ(i)X*_i f_i.
template <class Tree, class J, class Out>
SPWBC_INLINE void rneaBackwardStepOf(const Model<Tree>& model, Data<Tree>& data, Out& tau, int i) {
  const std::size_t b = std::size_t(i);
  const int p = Tree::parents[b];
  if constexpr (J::NV > 0) tau.template segment<J::NV>(Tree::idx_v[b]) = J::projectForce(model.axis[b], data.f[b]);
  if (p >= 0)
    data.f[std::size_t(p)] += childActForce<J>(data.liMi[b], isIdentityRotation(model.jointPlacement[b].R), data.f[b]);
}

/// Net force of a body, f = I a + v ×* I v (Newton-Euler, body frame).
SPWBC_INLINE Force bodyForce(const Inertia& Y, const Motion& v, const Motion& a) {
  return Y * a + crossForce(v, Y * v);
}

/// Forward step of the RNEA for body i (joint type J): λ(i)M_i, v_i, a_i (with the gravity offset)
/// and f_i.
template <bool WithVelocity, bool WithAcceleration, class Tree, class J>
SPWBC_INLINE void rneaForwardStepOf(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q,
                                    const Vec<Tree::NV>* v, const Vec<Tree::NV>* a, const Motion& a0, int i) {
  const std::size_t b = std::size_t(i);
  const int p = Tree::parents[b];
  fkPlacementOf<Tree, J, false>(model, data, q, i);
  const bool plain = isIdentityRotation(model.jointPlacement[b].R);
  Motion vi = Motion::Zero(), ai;
  if (p >= 0) {
    if constexpr (WithVelocity) vi = childActInvMotion<J>(data.liMi[b], plain, data.v[std::size_t(p)]);
    ai = childActInvMotion<J>(data.liMi[b], plain, data.a_gf[std::size_t(p)]);
  } else {
    ai = childActInvMotion<J>(data.liMi[b], plain, a0);
  }
  if constexpr (J::NV > 0) {
    if constexpr (WithVelocity) addJointMotion<J>(model.axis[b], v->template segment<J::NV>(Tree::idx_v[b]), vi, ai);
    if constexpr (WithAcceleration) addJointAcceleration<J>(model.axis[b], a->template segment<J::NV>(Tree::idx_v[b]), ai);
  }
  data.v[b] = vi;
  data.a_gf[b] = ai;
  if constexpr (WithVelocity)
    data.f[b] = bodyForce(model.inertia[b], vi, ai);
  else
    data.f[b] = model.inertia[b] * ai;
}

/// The RNEA as two run-time loops over the bodies (Tree tables; visitJoint picks each body's joint
/// type), so its code holds one forward and one backward step per distinct joint type rather than
/// one per body (docs/benchmarks.md: code size).
template <bool WithVelocity, bool WithAcceleration, class Tree, class Out>
void rneaImpl(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>* v,
              const Vec<Tree::NV>* a, Out& tau) {
  Motion a0 = Motion::Zero();
  a0.tail<3>() = -model.gravity;
  for (int i = 0; i < Tree::NB; ++i)
    visitJoint<Tree>(i, [&](auto J) {
      rneaForwardStepOf<WithVelocity, WithAcceleration, Tree, typename decltype(J)::type>(model, data, q, v, a, a0, i);
    });
  for (int i = Tree::NB - 1; i >= 0; --i)
    visitJoint<Tree>(i, [&](auto J) { rneaBackwardStepOf<Tree, typename decltype(J)::type>(model, data, tau, i); });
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
