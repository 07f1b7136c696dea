#pragma once
/// @file phase_problem.hpp
/// The prioritised task stack of Table I for one contact phase, assembled into the HQP of eq. 11
/// and solved. One class serves the three formulations:
///
///   FD     ξ = [v̇ (NV), λ_l (NC), λ_c]; level 0 includes the loop-acceleration rows (eq. 6)
///   RD     ξ = [v̇_bs (base + serial DoFs), λ_l (NC), λ_c]; parallel v̇ ≡ 0, no eq. 6 (Sec. IV-C)
///   Serial ξ = [v̇ (NV of the serial model), λ_c]; NC = 0 (the serial WBC inside DMC)
///
/// With the generalized force balance written as an affine function of ξ,
///   e(ξ) = H v̇ + C + g − J_lᵀ λ_l − J_cᵀ f_c = E ξ + (C + g),   f_c = Σ λ β (eq. 15),
/// the rows are (Table I):
///   level 0  Π_b e(ξ) = 0                           floating-base dynamics (eqs. 12-13), 6 rows
///            J_foot v̇ + J̇v_foot = 0                 non-slipping contacts (eq. 17), 6 per stance foot
///            J_l v̇ = γ                              loop acceleration (eq. 6), FD only
///            τ_min ≤ Π_a e(ξ) ≤ τ_max              actuated torque bounds (eq. 16)
///            0 ≤ λ_c ≤ λ̄                            friction pyramid (eq. 15), variable bounds
///   level 1  Π_p e(ξ) = 0                           zero torque at passive joints (eq. 14)
///            J_body v̇ + J̇v_body = a_body^des       body motion, PD law of eq. 18
///   level 2  J_foot v̇ + J̇v_foot = a_foot^des       swing-foot motion (eq. 18 for the foot)
///            W λ_c = wrench^ref                     contact wrench tracking (eq. 19)
///            λ_l = 0                                closed-loop constraint-force minimisation
/// After the solve the actuated torques are τ_a = Π_a e(ξ*) (eq. 16).
#include <algorithm>

#include <Eigen/Core>

#include "spwbc/model/tree.hpp"
#include "spwbc/qp/hqp.hpp"
#include "spwbc/wbc/friction_pyramid.hpp"
#include "spwbc/wbc/kinematics_inputs.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::wbc {

/// Desired task-space acceleration from the PD law of eq. 18, [ω̇; p̈] world:
///   ω̇ = K_p,ω log(R_ref Rᵀ) + K_d,ω (ω_ref − ω) + ω̇_ref,   p̈ = K_p (p_ref − p) + K_d (ṗ_ref − ṗ) + p̈_ref.
/// (The paper writes log(E_b E_bᵀ^mpc); with world-frame angular velocities the error rotation
/// that the PD law must reduce is R_ref Rᵀ.)
inline Motion pdAcceleration(const SE3& X, const Motion& twist, const FrameReference& ref, const PdGains& k) {
  Motion a;
  a.head<3>() = k.kp_ang.cwiseProduct(log3(ref.R * X.R.transpose())) +
                k.kd_ang.cwiseProduct(ref.twist.head<3>() - twist.head<3>()) + ref.accel.head<3>();
  a.tail<3>() = k.kp_lin.cwiseProduct(ref.p - X.p) + k.kd_lin.cwiseProduct(ref.twist.tail<3>() - twist.tail<3>()) +
                ref.accel.tail<3>();
  return a;
}

namespace detail {
// The task-row builders below are written once against dynamic-size views (Eigen::Ref) of the
// fixed-size storage, so that the many compile-time sizes of the controllers (Table V: 12
// problems) do not each instantiate their own copy: compile time stays linear in the number of
// problems with a small constant, and nothing allocates (every Ref binds to existing storage).
using MatRef = Eigen::Ref<Eigen::MatrixXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;
using CMatRef = Eigen::Ref<const Eigen::MatrixXd>;
using CVecRef = Eigen::Ref<const Eigen::VectorXd>;

/// Size-independent description of one phase problem.
struct Layout {
  int nv, nvd, nc, nf, na, np, nfeet, nvert;
  int ix_ll, ix_lc;
  bool loop_accel;
  const int* vsel;        // nvd velocity indices of the acceleration variables
  const int* base_v;      // 6
  const int* actuated_v;  // na
  const int* passive_v;   // np
  const bool* contact;    // nfeet
  const int* slot;        // nfeet: block of λ_c, or -1
};

/// Rows J(:, vsel) of a task Jacobian into A (rows r .. r + J.rows()), times w.
inline void selectedColumns(const Layout& L, const CMatRef& J, Scalar w, MatRef A, int r) {
  for (int j = 0; j < L.nvd; ++j) A.block(r, j, J.rows(), 1) = w * J.col(L.vsel[j]);
}
}  // namespace detail

template <class Tree_, int NC_, ContactPhase P, Formulation F, int NFEET = 2, int NVERT = 4>
class PhaseProblem {
 public:
  using Tree = Tree_;
  static constexpr ContactPhase phase = P;
  static constexpr Formulation formulation = F;
  static constexpr int NV = Tree::NV;
  static constexpr int NC = NC_;                       ///< loop rows = λ_l variables
  static constexpr int NA = Tree::NV_ACTUATED;
  static constexpr int NP = Tree::NV_PASSIVE;
  static constexpr bool kReduced = F == Formulation::RD;
  static constexpr bool kLoopAccel = F == Formulation::FD && NC > 0;
  static constexpr int NVD = kReduced ? Tree::NV_BASE + Tree::NV_SERIAL : NV;  ///< acceleration variables
  static constexpr int NCONT = numContacts(P);
  static constexpr int NF = 4 * NVERT * NCONT;         ///< pyramid coefficients (4 edges per vertex)
  static constexpr int NX = NVD + NC + NF;             ///< n_q of Table V
  static constexpr int N_LOOP_ROWS = kLoopAccel ? NC : 0;  ///< n_c of Table V
  static constexpr int IX_LL = NVD, IX_LC = NVD + NC;  ///< offsets of λ_l and λ_c in ξ
  static constexpr int L0_EQ = 6 + 6 * NCONT + N_LOOP_ROWS;
  static constexpr int L0_IN = NA;
  static constexpr int L1_EQ = NP + 6;
  static constexpr int L2_EQ = 6 * (NFEET - NCONT) + 6 * NCONT + NC;
  static_assert(F != Formulation::Serial || NC == 0, "the serial WBC has no loops");
  static_assert(Tree::NV_BASE == 6, "the WBC is for floating-base robots");

  using Hqp = qp::Hqp<NX, qp::Level<L0_EQ, L0_IN>, qp::Level<L1_EQ, 0>, qp::Level<L2_EQ, 0>>;
  using Kin = WbcKinematics<NV, NC, NFEET, NVERT>;

  /// Velocity indices of the acceleration variables: all DoFs (FD, Serial) or base + serial (RD).
  static constexpr std::array<int, NVD> vsel = [] {
    std::array<int, NVD> r{};
    if constexpr (kReduced) {
      for (int i = 0; i < NVD; ++i) r[std::size_t(i)] = Tree::base_serial_v[std::size_t(i)];
    } else {
      for (int i = 0; i < NVD; ++i) r[std::size_t(i)] = i;
    }
    return r;
  }();

  // ---- results of the last solve
  Vec<NX> xi = Vec<NX>::Zero();            ///< ξ*
  Vec<NV> vdot = Vec<NV>::Zero();          ///< v̇* (zeros at the parallel DoFs for RD)
  Vec<NC> lambda_l = Vec<NC>::Zero();      ///< loop constraint forces
  Vec<NF> lambda_c = Vec<NF>::Zero();      ///< friction-pyramid coefficients
  Vec<NA> tau = Vec<NA>::Zero();           ///< actuated torques τ_a (eq. 16), order Tree::actuated_v
  Vec<NV> residual = Vec<NV>::Zero();      ///< e(ξ*) at the non-actuated rows (zero if exact)
  std::array<Force, NFEET> foot_wrench{};  ///< contact wrench per foot, world, about the sole centre
  qp::QpStatus status = qp::QpStatus::NotSolved;

  Hqp hqp;

  PhaseProblem() {
    for (auto& w : foot_wrench) w.setZero();
    E_.setZero();
    e_.setZero();
    for (int s = 0; s < NFEET; ++s) {
      contact_[s] = inContact(P, s);
      slot_[s] = contactSlot(P, s);
    }
    layout_ = detail::Layout{NV, NVD, NC, NF, NA, NP, NFEET, NVERT, IX_LL, IX_LC, kLoopAccel, vsel.data(),
                             Tree::base_v.data(), Tree::actuated_v.data(), Tree::passive_v.data(), contact_, slot_};
  }
  PhaseProblem(const PhaseProblem&) = delete;
  PhaseProblem& operator=(const PhaseProblem&) = delete;

  /// Fills every level from the tick's kinematics, references and limits, and solves (eq. 11).
  qp::QpStatus solve(const Kin& k, const WbcReferences& ref, const WbcSettings& s, const Vec<NA>& tau_lo,
                     const Vec<NA>& tau_hi, Scalar mu, bool warm_start = true) {
    basis_ = pyramidBasis(mu);
    buildForceBalance(k);
    fillLevel0(k, s, tau_lo, tau_hi);
    fillLevel1(k, ref, s);
    fillLevel2(k, ref, s);
    status = hqp.solve(warm_start);
    extract(k);
    return status;
  }

  /// E of e(ξ) = E ξ + (C + g), NV×NX (for tests and diagnostics).
  const Mat<NV, NX>& forceBalanceMatrix() const { return E_; }

 private:
  Mat<NV, NX> E_;
  Vec<NV> e_;
  Mat<3, 4> basis_;
  bool contact_[NFEET];
  int slot_[NFEET];
  detail::Layout layout_;

  void buildForceBalance(const Kin& k) {
    const detail::Layout& L = layout_;
    detail::MatRef E(E_);
    E.setZero();
    for (int j = 0; j < NVD; ++j) E.col(j) = k.H.col(vsel[std::size_t(j)]);
    if constexpr (NC > 0) E.middleCols(IX_LL, NC) = -k.Jl.transpose();
    for (int side = 0; side < NFEET; ++side) {
      if (L.slot[side] < 0) continue;
      for (int vtx = 0; vtx < NVERT; ++vtx) {
        const int c0 = IX_LC + (L.slot[side] * NVERT + vtx) * 4;
        // J_cᵀ f = Σ Jpᵀ β λ (a fixed-size product: dynamic-size GEMM could allocate its blocking buffers)
        const Mat<NV, 4> G = -(k.Jvert[std::size_t(side)][std::size_t(vtx)].transpose() * basis_);
        E.middleCols(c0, 4) = G;
      }
    }
  }

  void fillLevel0(const Kin& k, const WbcSettings& s, const Vec<NA>& tau_lo, const Vec<NA>& tau_hi) {
    auto& Lv = hqp.template level<0>();
    detail::MatRef A(Lv.A);
    detail::VecRef b(Lv.b);
    const detail::CMatRef E(E_);
    const detail::CVecRef nle(k.nle);
    A.setZero();
    int r = 0;
    for (int i = 0; i < 6; ++i, ++r) {  // eq. 13
      A.row(r) = E.row(Tree::base_v[std::size_t(i)]);
      b(r) = -nle(Tree::base_v[std::size_t(i)]);
    }
    for (int side = 0; side < NFEET; ++side) {  // eq. 17
      if (!contact_[side]) continue;
      detail::selectedColumns(layout_, detail::CMatRef(k.Jfoot[std::size_t(side)]), 1.0, A, r);
      b.segment(r, 6) = -k.dJv_foot[std::size_t(side)];
      r += 6;
    }
    if constexpr (kLoopAccel) {  // eq. 6
      detail::selectedColumns(layout_, detail::CMatRef(k.Jl), 1.0, A, r);
      b.segment(r, NC) = detail::CVecRef(k.gamma);
      r += NC;
    }
    detail::MatRef D(Lv.D);
    detail::VecRef lo(Lv.lo), hi(Lv.hi);
    for (int i = 0; i < NA; ++i) {  // eq. 16
      const int dof = Tree::actuated_v[std::size_t(i)];
      D.row(i) = E.row(dof);
      lo(i) = tau_lo(i) - nle(dof);
      hi(i) = tau_hi(i) - nle(dof);
    }
    detail::VecRef lb(hqp.lb), ub(hqp.ub);
    lb.setConstant(-qp::kInf);
    ub.setConstant(qp::kInf);
    if constexpr (NF > 0) {  // eq. 15
      lb.tail(NF).setZero();
      ub.tail(NF).setConstant(s.max_pyramid_coefficient);
    }
  }

  void fillLevel1(const Kin& k, const WbcReferences& ref, const WbcSettings& s) {
    auto& Lv = hqp.template level<1>();
    detail::MatRef A(Lv.A);
    detail::VecRef b(Lv.b);
    const detail::CMatRef E(E_);
    A.setZero();
    int r = 0;
    for (int i = 0; i < NP; ++i, ++r) {  // eq. 14
      const int dof = Tree::passive_v[std::size_t(i)];
      A.row(r) = s.w_passive_torque * E.row(dof);
      b(r) = -s.w_passive_torque * k.nle(dof);
    }
    const Motion a = pdAcceleration(k.body, k.body_twist, ref.body, s.body_gains);  // eq. 18
    detail::selectedColumns(layout_, detail::CMatRef(k.Jbody), s.w_body, A, r);
    b.segment(r, 6) = s.w_body * (a - k.dJv_body);
  }

  void fillLevel2(const Kin& k, const WbcReferences& ref, const WbcSettings& s) {
    auto& Lv = hqp.template level<2>();
    detail::MatRef A(Lv.A);
    detail::VecRef b(Lv.b);
    A.setZero();
    b.setZero();
    int r = 0;
    for (int side = 0; side < NFEET; ++side) {
      const auto sd = std::size_t(side);
      if (contact_[side]) {  // eq. 19: wrench about the sole centre from the pyramid coefficients
        for (int vtx = 0; vtx < NVERT; ++vtx) {
          const int c0 = IX_LC + (slot_[side] * NVERT + vtx) * 4;
          const Vector3 arm = k.pvert[sd][std::size_t(vtx)] - k.sole_center[sd];
          for (int e = 0; e < 4; ++e) {
            const Vector3 bb = basis_.col(e);
            A.block(r, c0 + e, 3, 1) = s.w_force * arm.cross(bb);
            A.block(r + 3, c0 + e, 3, 1) = s.w_force * bb;
          }
        }
        b.segment(r, 6) = s.w_force * ref.wrench[sd];
      } else {  // swing foot (eq. 18 for the foot frame)
        const Motion a = pdAcceleration(k.foot[sd], k.foot_twist[sd], ref.foot[sd], s.swing_gains);
        detail::selectedColumns(layout_, detail::CMatRef(k.Jfoot[sd]), s.w_swing, A, r);
        b.segment(r, 6) = s.w_swing * (a - k.dJv_foot[sd]);
      }
      r += 6;
    }
    if constexpr (NC > 0) A.block(r, IX_LL, NC, NC).diagonal().setConstant(s.w_loop_force);
  }

  void extract(const Kin& k) {
    xi = hqp.solution();
    const detail::CVecRef x(xi);
    vdot.setZero();
    for (int j = 0; j < NVD; ++j) vdot(vsel[std::size_t(j)]) = x(j);
    if constexpr (NC > 0) lambda_l = xi.template segment<NC>(IX_LL);
    if constexpr (NF > 0) lambda_c = xi.template tail<NF>();
    detail::VecRef e(e_);
    e = detail::CMatRef(E_).lazyProduct(x);  // coefficient-based: never allocates
    e += detail::CVecRef(k.nle);
    for (int i = 0; i < NA; ++i) tau(i) = e(Tree::actuated_v[std::size_t(i)]);
    residual = e_;
    for (int i = 0; i < NA; ++i) residual(Tree::actuated_v[std::size_t(i)]) = 0;
    for (int side = 0; side < NFEET; ++side) {
      const auto sd = std::size_t(side);
      foot_wrench[sd].setZero();
      if (slot_[side] < 0) continue;
      for (int vtx = 0; vtx < NVERT; ++vtx) {
        const Vector3 f = basis_ * xi.template segment<4>(IX_LC + (slot_[side] * NVERT + vtx) * 4);
        foot_wrench[sd].template head<3>() += (k.pvert[sd][std::size_t(vtx)] - k.sole_center[sd]).cross(f);
        foot_wrench[sd].template tail<3>() += f;
      }
    }
  }
};

}  // namespace spwbc::wbc
