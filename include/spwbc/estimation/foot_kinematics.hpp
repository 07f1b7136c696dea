#pragma once
/// @file foot_kinematics.hpp
/// The leg-kinematics measurement of the estimator (bloesch_ekf.hpp) for a tree with loops: the
/// position of each foot's contact point relative to the base, in base axes,
///     s_i = R_bᵀ (p_i − p_b),
/// and its Jacobian with respect to the actuated encoders, through the loops. With the loops
/// closed, J_la δq_a + J_lu δq_u = 0 for the passive loop DoFs u (LS::forward_v), whose
/// minimum-norm solution (the one the forward solvers pick, eqs. 7-8) is
///     δq_u = G δq_a,   G = −J_luᵀ (J_lu J_luᵀ)⁻¹ J_la,
/// so that  ∂s_i/∂q_a = R_bᵀ (J_p,a + J_p,u G)   (J_p: the contact point's world-axes Jacobian).
/// Call it at the q of hardware::updateState (passive joints from the forward position solver);
/// the base segment of q does not change s_i or the Jacobian.
#include <array>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/estimation/status.hpp"
#include "spwbc/loops/constraints.hpp"
#include "spwbc/loops/solvers.hpp"

namespace spwbc::estimation {

/// Workspace of footKinematics (one per thread; a few kB: keep it static or a member).
template <class LS>
struct FootKinematicsData {
  using Tree = typename LS::Tree;
  static constexpr int NV = Tree::NV, NA = Tree::NV_ACTUATED, NC = LS::NC, NU = LS::NV_FORWARD;
  Mat<3, NV> Jp = Mat<3, NV>::Zero();   ///< contact-point Jacobian, world axes
  Mat<NC, NU> A = Mat<NC, NU>::Zero();  ///< J_lu: loop Jacobian, passive loop columns
  Mat<NC, NA> B = Mat<NC, NA>::Zero();  ///< J_la: actuated columns
  Mat<NC, NC> gram = Mat<NC, NC>::Zero();
  spwbc::detail::PivotedCholesky<NC> chol;
  Mat<NU, NA> G = Mat<NU, NA>::Zero();  ///< ∂q_u/∂q_a
  int rank = 0;                         ///< rank of J_lu J_luᵀ at the last call
};

/// Contact point `point` (body frame) of body `bodies[i]` for NF feet: s[i] (base axes) and
/// J[i] = ∂s[i]/∂q_a (3 × NA, actuated order Tree::actuated_v). Runs computeJointJacobians and
/// computeLoopJacobian at q. InvalidInput on a non-finite q or if J_lu lost rank (singular
/// mechanism; s and J are then not written).
template <class LS, std::size_t NF>
EstimatorStatus footKinematics(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                               const std::array<int, NF>& bodies, const std::array<Vector3, NF>& points,
                               FootKinematicsData<LS>& kd, std::array<Vector3, NF>& s,
                               std::array<Mat<3, LS::Tree::NV_ACTUATED>, NF>& J) {
  using Tree = typename LS::Tree;
  using KD = FootKinematicsData<LS>;
  if (!q.allFinite()) return EstimatorStatus::InvalidInput;
  computeJointJacobians(model, data, q);
  computeLoopJacobian(model, data, lm, ld);
  for (int k = 0; k < KD::NU; ++k) kd.A.col(k) = ld.J.col(LS::forward_v[std::size_t(k)]);
  for (int j = 0; j < KD::NA; ++j) kd.B.col(j) = ld.J.col(Tree::actuated_v[std::size_t(j)]);
  kd.gram.noalias() = kd.A * kd.A.transpose();
  kd.chol.compute(kd.gram, 1e-12);
  kd.rank = kd.chol.rank;
  const int expected = lm.rank_forward >= 0 ? lm.rank_forward : std::min(KD::NC, KD::NU);
  if (kd.rank < expected) return EstimatorStatus::InvalidInput;
  for (int j = 0; j < KD::NA; ++j) kd.G.col(j) = -(kd.A.transpose() * kd.chol.solve(kd.B.col(j)));
  if (!kd.G.allFinite()) return EstimatorStatus::InvalidInput;
  const SE3& oMb = data.oMi[0];
  for (std::size_t i = 0; i < NF; ++i) {
    getPointJacobian(model, data, bodies[i], points[i], kd.Jp);
    const Vector3 p = data.oMi[std::size_t(bodies[i])].actPoint(points[i]);
    s[i].noalias() = oMb.R.transpose() * (p - oMb.p);
    Mat<3, KD::NA> Jw;
    for (int j = 0; j < KD::NA; ++j) Jw.col(j) = kd.Jp.col(Tree::actuated_v[std::size_t(j)]);
    for (int k = 0; k < KD::NU; ++k) Jw.noalias() += kd.Jp.col(LS::forward_v[std::size_t(k)]) * kd.G.row(k);
    J[i].noalias() = oMb.R.transpose() * Jw;
  }
  return EstimatorStatus::Ok;
}

}  // namespace spwbc::estimation
