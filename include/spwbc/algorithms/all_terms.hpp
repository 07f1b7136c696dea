#pragma once
/// @file all_terms.hpp
/// Everything a whole-body-control tick reads from the tree at one state (q, v), from one forward
/// sweep (with the World-frame inertias in a loop of their own) and one backward sweep (in the
/// spirit of Pinocchio's computeAllTerms):
///   forward, per body i (root to leaves):
///     λ(i)M_i, oM_i                                   (forwardKinematics)
///     J_i = oX_i S_i                                  (computeJointJacobians, World frame)
///     oI_i = oX*_i I_i iX_o                           (CRBA, World-frame inertia; a loop of its own)
///     v_i = iX_λ v_λ + S_i q̇_i,  a_i = iX_λ a_λ + v_i × S_i q̇_i   (computeBiasAccelerations: v̇ = 0)
///     a^g_i = a_i + iX_o [0; -g] = a_i + [0; oR_iᵀ (-g)]          (the RNEA's gravity-offset acceleration)
///     f_i = I_i a^g_i + v_i ×* I_i v_i                (RNEA at v̇ = 0)
///   backward, per body i (leaves to root):
///     (C + g)_i = S_iᵀ f_i,  f_λ += λX*_i f_i        (nonLinearEffects)
///     F_i = I^c_i J_i,  H_ji = J_jᵀ F_i (j ⪯ i),  I^c_λ += I^c_i      (crba, World frame)
/// Afterwards data holds what the single algorithms would leave for the same state: liMi, oMi, J,
/// v, a (read by getFrameJacobian, getPointJacobian, frameBiasAcceleration), a_gf, f, Ycrb,
/// nle = C + g and M = H (full symmetric).
#include "spwbc/algorithms/crba.hpp"
#include "spwbc/algorithms/rnea.hpp"

namespace spwbc {

/// Placements, World joint Jacobians, body velocities, bias accelerations, C + g (data.nle) and
/// H (data.M) at (q, v) in one forward pass (and the inertia loop) and one backward pass.
template <class Tree>
void computeAllTerms(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v) {
  const Vector3 minus_g = -model.gravity;
  // Run-time loops over the bodies, one copy of each step per joint type (visitJoint).
  for (int i = 0; i < Tree::NB; ++i)
    visitJoint<Tree>(i, [&](auto J) {
      using JT = typename decltype(J)::type;
      const std::size_t b = std::size_t(i);
      detail::fkPlacementOf<Tree, JT>(model, data, q, i);
      detail::jointJacobianColumnsOf<Tree, JT>(model, data, i);
      detail::velocityAccelerationStepOf<false, Tree, JT>(model, data, v, nullptr, i);
      Motion ag = data.a[b];
      ag.template tail<3>().noalias() += data.oMi[b].R.transpose() * minus_g;
      data.a_gf[b] = ag;
      data.f[b] = detail::bodyForce(model.inertia[b], data.v[b], ag);
    });
  detail::crbaWorldInertias(model, data);
  for (int i = Tree::NB - 1; i >= 0; --i)
    visitJoint<Tree>(i, [&](auto J) { detail::rneaBackwardStepOf<Tree, typename decltype(J)::type>(model, data, data.nle, i); });
  detail::crbaBackwardPass(data);
}

}  // namespace spwbc
