#pragma once
/// @file swing_spik.hpp
/// Joint references of a swing leg for the drives (Fig. 5's SPIK): the serial joints that put a
/// contact frame on its reference pose (leg inverse kinematics), then the motors of the leg's
/// parallel mechanisms from the loops' inverse solver (SPIK, eq. 8).
///
///   leg DoFs     the serial DoFs between the floating base and the frame's body (Tree::vSupports),
///                exactly 6 (static_assert): a 6-DoF leg, as the reference robots'
///   IK           damped Gauss-Newton on them, the base and the other leg at the state q:
///                  δ = (J_legᵀ J_leg + μ I)⁻¹ J_legᵀ [log(R* Rᵀ); p* − p],   J = LocalWorldAligned
///                `iterations` steps from q (warm: the leg is near its reference every tick)
///   SPIK         solveInversePosition: the parallel DoFs (motors, rods) that close the loops
///                with the serial angles of the IK
/// Fixed size, no heap; the caller owns Data / LoopData workspaces.
#include <array>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/loops/solvers.hpp"
#include "spwbc/spatial/so3.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::locomotion {

/// The serial DoFs of the chain from the base to `Body` (velocity indices, base excluded).
template <class Tree, int Body>
constexpr auto legDofs() {
  constexpr int n = [] {
    int c = 0;
    for (int k = 6; k < Tree::NV; ++k)
      c += Tree::vSupports(k, Body) && Tree::mechanisms[std::size_t(Tree::bodyOfV(k))] == Mechanism::Serial;
    return c;
  }();
  std::array<int, std::size_t(n)> r{};
  int i = 0;
  for (int k = 6; k < Tree::NV; ++k)
    if (Tree::vSupports(k, Body) && Tree::mechanisms[std::size_t(Tree::bodyOfV(k))] == Mechanism::Serial) r[std::size_t(i++)] = k;
  return r;
}

struct SwingIkSettings {
  int iterations = 3;      ///< Gauss-Newton steps per call
  Scalar damping = 1e-6;   ///< μ
};

struct SwingIkResult {
  bool ok = false;         ///< the loops closed (SPIK) and the result is finite
  Scalar pose_error = 0;   ///< ‖[log(R* Rᵀ); p* − p]‖ after the last step (before SPIK) [rad, m]
};

/// q_out: q with the leg of `Body` (serial DoFs and the loops' parallel DoFs) moved so that the
/// frame (Body, placement) reaches ref.R, ref.p. The other coordinates stay those of q.
template <class LS, int Body>
SwingIkResult swingLegReferences(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                 const LoopModel<LS>& loops, LoopData<LS>& ld, const Vec<LS::Tree::NQ>& q,
                                 const SE3& placement, const wbc::FrameReference& ref, Vec<LS::Tree::NQ>& q_out,
                                 const SwingIkSettings& s = {}) {
  using Tree = typename LS::Tree;
  static constexpr auto leg = legDofs<Tree, Body>();
  static_assert(leg.size() == 6, "swingLegReferences: the chain from the base to the frame's body needs exactly 6 serial DoFs");
  static_assert([] {
    for (int k : leg)
      if (Tree::nvs[std::size_t(Tree::bodyOfV(k))] != 1 || Tree::nqs[std::size_t(Tree::bodyOfV(k))] != 1) return false;
    return true;
  }(), "swingLegReferences: the leg's joints must be 1-DoF (revolute or prismatic)");
  SwingIkResult r;
  q_out = q;
  Vector6 e = Vector6::Zero();
  for (int it = 0; it <= s.iterations; ++it) {
    computeJointJacobians(model, data, q_out);
    const SE3 T = data.oMi[std::size_t(Body)] * placement;
    e << log3(ref.R * T.R.transpose()), ref.p - T.p;
    if (it == s.iterations) break;
    Mat<6, Tree::NV> J;
    getFrameJacobian(model, data, Body, placement, ReferenceFrame::LocalWorldAligned, J);
    Mat<6, 6> Jl;
    for (int c = 0; c < 6; ++c) Jl.col(c) = J.col(leg[std::size_t(c)]);
    const Vector6 dq = (Jl.transpose() * Jl + s.damping * Mat<6, 6>::Identity()).ldlt().solve(Jl.transpose() * e);
    for (int c = 0; c < 6; ++c) q_out[Tree::idx_q[std::size_t(Tree::bodyOfV(leg[std::size_t(c)]))]] += dq[c];
  }
  r.pose_error = e.norm();
  r.ok = solveInversePosition(model, data, loops, ld, q_out).ok() && q_out.allFinite();
  return r;
}

}  // namespace spwbc::locomotion
