#pragma once
/// @file kinematics_inputs.hpp
/// The model quantities one WBC tick needs, computed once per tick (computeWbcKinematics) and
/// read by the tasks (wbc/tasks.hpp) through a size-independent TaskContext. Jacobians are
/// ReferenceFrame::LocalWorldAligned ([ω; ṗ] rows), bias terms J̇v in the same frame.
///
/// Contact wrench maps (eqs. 15, 19): contact c with vertices x_v (contact frame) and pyramid
/// edges β_j = R_c (n ± μ t) (the contact frame's z is the normal n) has 4·nvert coefficients λ;
/// the wrench about the contact frame origin o_c in world axes is F_c = W_c λ with columns
/// [ (p_v − o_c) × β_j ; β_j ], so that J_cᵀ f = J_oᵀ W_c λ with J_o the frame's 6-row Jacobian.
#include <array>

#include "spwbc/algorithms/all_terms.hpp"
#include "spwbc/algorithms/bias_acceleration.hpp"
#include "spwbc/algorithms/center_of_mass.hpp"
#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/wbc/description.hpp"

namespace spwbc::wbc {

/// Columns of the contact wrench map of one contact (kMaxContactVertices · 4).
inline constexpr int kMaxContactCoefficients = kMaxContactVertices * kPyramidEdges;

template <class Tree_, int NC_, int NF_, int NCT_>
struct WbcKinematics {
  using Tree = Tree_;
  static constexpr int NV = Tree::NV, NQ = Tree::NQ, NC = NC_, NF = NF_, NCT = NCT_;
  Vec<NQ> q = Vec<NQ>::Zero();
  Vec<NV> v = Vec<NV>::Zero();
  Mat<NV, NV> H = Mat<NV, NV>::Zero();   ///< joint-space inertia (eq. 9)
  Vec<NV> nle = Vec<NV>::Zero();         ///< C + g (eq. 9)
  Mat<NC, NV> Jl = Mat<NC, NV>::Zero();  ///< loop Jacobian J_l (eq. 3)
  Vec<NC> gamma = Vec<NC>::Zero();       ///< J_l v̇ = γ (eq. 6); computed only when needed (FD)
  // operational frames
  std::array<SE3, std::size_t(NF)> frame{};
  std::array<Motion, std::size_t(NF)> twist{};      ///< [ω; ṗ] world
  std::array<Motion, std::size_t(NF)> dJv{};        ///< J̇v, LocalWorldAligned
  std::array<Mat<6, NV>, std::size_t(NF)> J{};      ///< LocalWorldAligned
  // contacts
  std::array<Mat<6, kMaxContactCoefficients>, std::size_t(NCT)> W{};  ///< wrench maps W_c (file comment)
  // centre of mass (only when a task needs it)
  Vector3 com = Vector3::Zero(), com_vel = Vector3::Zero(), com_dJv = Vector3::Zero();
  Mat<3, NV> Jcom = Mat<3, NV>::Zero();

  WbcKinematics() {
    for (auto& x : J) x.setZero();
    for (auto& x : W) x.setZero();
    for (auto& x : twist) x.setZero();
    for (auto& x : dJv) x.setZero();
  }
};

/// Fills k from (q, v) with one computeAllTerms pass: H, C + g, the frames (pose, twist, Jacobian, J̇v) of the bodies
/// frame_body with placements params.frame_placement, the contact wrench maps, and the CoM terms
/// if `com`. Leaves data.oMi / data.J at q and data.v / data.a at (q, v, v̇ = 0) for the loops.
template <class D, class Tree, class Kin>
void computeWbcKinematics(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v,
                          const std::array<int, std::size_t(D::Frames::N)>& frame_body, const RobotParameters<D>& params,
                          bool com, Kin& k) {
  using Contacts = typename D::Contacts;
  k.q = q;
  k.v = v;
  computeAllTerms(model, data, q, v);  // one pass: oMi, J, v, a (v̇ = 0), C + g, H
  k.H = data.M;
  k.nle = data.nle;
  for (int f = 0; f < D::Frames::N; ++f) {
    const auto fs = std::size_t(f);
    getFrameJacobian(model, data, frame_body[fs], params.frame_placement[fs], ReferenceFrame::LocalWorldAligned, k.J[fs]);
    k.frame[fs] = data.oMi[std::size_t(frame_body[fs])] * params.frame_placement[fs];
    k.twist[fs] = k.J[fs] * v;
  }
  if (com) {
    k.com = centerOfMass(model, data);  // subtree masses / CoMs from data.oMi
    centerOfMassJacobianFromSubtrees(model, data, k.Jcom);
    k.com_vel = k.Jcom * v;
  }
  for (int f = 0; f < D::Frames::N; ++f) {
    const auto fs = std::size_t(f);
    k.dJv[fs] = frameBiasAcceleration(model, data, frame_body[fs], params.frame_placement[fs], ReferenceFrame::LocalWorldAligned);
  }
  if (com) {  // c̈ bias = Σ m_i p̈_i(v̇ = 0) / m at the body CoMs
    k.com_dJv.setZero();
    for (int i = 0; i < Tree::NB; ++i)
      k.com_dJv += model.inertia[std::size_t(i)].m * pointBiasAcceleration(model, data, i, model.inertia[std::size_t(i)].com());
    k.com_dJv /= model.totalMass();
  }
  for (int c = 0; c < Contacts::N; ++c) {
    const auto cs = std::size_t(c);
    const SE3& X = k.frame[std::size_t(Contacts::frame[cs])];
    const Scalar mu = params.friction[cs];
    k.W[cs].setZero();
    for (int vtx = 0; vtx < Contacts::nvert[cs]; ++vtx) {
      const Vector3 arm = Contacts::kind[cs] == ContactKind::Point ? Vector3::Zero() : Vector3(X.R * params.vertices[cs][std::size_t(vtx)]);
      for (int e = 0; e < kPyramidEdges; ++e) {
        const Vector3 local(e == 0 ? mu : (e == 1 ? -mu : 0.0), e == 2 ? mu : (e == 3 ? -mu : 0.0), 1.0);
        const Vector3 beta = X.R * local;
        const int col = vtx * kPyramidEdges + e;
        k.W[cs].template block<3, 1>(0, col) = arm.cross(beta);
        k.W[cs].template block<3, 1>(3, col) = beta;
      }
    }
  }
}

}  // namespace spwbc::wbc
