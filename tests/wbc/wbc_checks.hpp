#pragma once
// Independent checks of a whole-body controller's solution, for any description: the full
// equations of motion through RNEA (eq. 9), the loop layer's J_l and γ (eqs. 3, 6), contact
// Jacobians at the contact frames (eq. 17), and the QP's unclamped torques against the limits.
#include <algorithm>
#include <random>

#include "spwbc/algorithms.hpp"
#include "spwbc/loops/loops.hpp"
#include "spwbc/wbc/controller.hpp"

namespace spwbc::test {

struct WbcChecks {
  Scalar base = 0, passive = 0, actuated = 0, loop_acc = 0, contact = 0, torque_excess = 0;
};

/// Residuals of out at (q, v): e = RNEA(q, v, v̇*) − J_lᵀ λ_l − Σ_c J_cᵀ F_c; base and passive rows
/// of e, |e_actuated − τ_unclamped|, ‖J_l v̇* − γ‖, ‖J_c v̇* + J̇_c v‖ of the closed contacts, and
/// max(|τ_unclamped| − τ̄).
template <class D>
WbcChecks checkSolution(const Model<typename D::Tree>& model, Data<typename D::Tree>& data,
                        const LoopModel<typename D::Loops>& loops, LoopData<typename D::Loops>& ld,
                        const wbc::RobotParameters<D>& params, const Vec<D::Tree::NQ>& q, const Vec<D::Tree::NV>& v,
                        const wbc::WbcOutput<D>& out, int mode) {
  using Tree = typename D::Tree;
  constexpr int NV = Tree::NV;
  WbcChecks c;
  Vec<NV> e = rnea(model, data, q, v, out.vdot);
  computeJointJacobians(model, data, q);
  computeLoopJacobian(model, data, loops, ld);
  e -= ld.J.transpose() * out.lambda_l;
  bool active[D::Contacts::N];
  [&]<int... M>(std::integer_sequence<int, M...>) {
    ((mode == M ? (std::copy(D::Modes::template At<M>::active.begin(), D::Modes::template At<M>::active.end(), active), 0) : 0), ...);
  }(std::make_integer_sequence<int, D::Modes::N>{});
  for (int k = 0; k < D::Contacts::N; ++k) {
    if (!active[k]) continue;
    const int f = D::Contacts::frame[std::size_t(k)];
    const int body = D::Frames::body[std::size_t(f)];
    const SE3& X = params.frame_placement[std::size_t(f)];
    Mat<6, NV> Jc;
    computeJointJacobians(model, data, q);
    getFrameJacobian(model, data, body, X, ReferenceFrame::LocalWorldAligned, Jc);
    e -= Jc.transpose() * out.wrench[std::size_t(k)];
    computeBiasAccelerations(model, data, q, v);
    const Motion bias = frameBiasAcceleration(model, data, body, X, ReferenceFrame::LocalWorldAligned);
    const Motion acc = Jc * out.vdot + bias;  // a point contact holds only its origin (rows 3..5)
    c.contact = std::max(c.contact, D::Contacts::dim[std::size_t(k)] == 6 ? acc.norm() : acc.tail<3>().norm());
  }
  for (int k : Tree::base_v) c.base = std::max(c.base, std::abs(e[k]));
  for (int k : Tree::passive_v) c.passive = std::max(c.passive, std::abs(e[k]));
  for (int i = 0; i < Tree::NV_ACTUATED; ++i) {
    const int k = Tree::actuated_v[std::size_t(i)];
    c.actuated = std::max(c.actuated, std::abs(e[k] - out.tau_unclamped[i]));
    c.torque_excess = std::max(c.torque_excess, std::abs(out.tau_unclamped[i]) - model.effortLimit[k]);
  }
  computeBiasAccelerations(model, data, q, v);
  computeLoopBias(model, data, loops, ld);
  c.loop_acc = (ld.J * out.vdot - ld.gamma).norm();
  return c;
}

/// A closed random state near q0: actuated joints perturbed by ±amp (inside their limits), the loops
/// closed by the forward solvers (passive from actuated), base and actuated velocities ±vamp with
/// the passive ones from the loops. False if a solver failed.
template <class LS, class Rng>
bool randomClosedStateNear(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data, const LoopModel<LS>& loops,
                           LoopData<LS>& ld, const Vec<LS::Tree::NQ>& q0, Rng& rng, Vec<LS::Tree::NQ>& q,
                           Vec<LS::Tree::NV>& v, Scalar amp, Scalar vamp) {
  using Tree = typename LS::Tree;
  std::uniform_real_distribution<Scalar> u(-1, 1);
  q = q0;
  for (int k : Tree::actuated_v) {
    const int iq = Tree::idx_q[std::size_t(Tree::bodyOfV(k))];
    q[iq] = std::clamp(q[iq] + amp * u(rng), model.lowerPositionLimit[iq] + 0.05, model.upperPositionLimit[iq] - 0.05);
  }
  if (!solveForwardPosition(model, data, loops, ld, q).ok()) return false;
  v.setZero();
  for (int k = 0; k < 6; ++k) v[k] = vamp * u(rng);
  for (int k : Tree::actuated_v) v[k] = vamp * u(rng);
  return solveForwardVelocity(model, data, loops, ld, q, v).ok();
}

}  // namespace spwbc::test
