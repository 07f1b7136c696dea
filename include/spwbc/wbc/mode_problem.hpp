#pragma once
/// @file mode_problem.hpp
/// The task stack of one contact mode in one formulation, assembled into the HQP of eq. 11 and
/// solved (Table I). One class serves the formulations:
///
///   FD     ξ = [v̇ (NV), λ_l (NC), λ_c];  LoopAcceleration contributes eq. 6's NC rows
///   RD     ξ = [v̇_bs (base + serial DoFs), λ_l (NC), λ_c]; parallel v̇ ≡ 0, no eq. 6 (Sec. IV-C)
///   Serial ξ = [v̇ (NV of the serial model), λ_c]; NC = 0 (the serial WBC inside DMC)
///
/// With the force balance e(ξ) = E ξ + (C + g) (task_context.hpp), the actuated torques of the
/// solution are τ_a = Π_a e(ξ*) (eq. 16). All sizes (Table V: n_q = NX, n_c = N_LOOP_ROWS) are
/// compile-time constants of ModeTraits.
#include <algorithm>
#include <array>

#include "spwbc/wbc/formulation.hpp"
#include "spwbc/wbc/kinematics_inputs.hpp"
#include "spwbc/wbc/serial_model.hpp"
#include "spwbc/wbc/stack.hpp"

namespace spwbc::wbc {

namespace detail {
template <class PD>
constexpr auto problemBodyMap() {
  if constexpr (requires { typename PD::Full; }) {
    return SerialTree<typename PD::Full::Loops>::full_to_serial;
  } else {
    std::array<int, std::size_t(PD::Tree::NB)> m{};
    for (int i = 0; i < PD::Tree::NB; ++i) m[std::size_t(i)] = i;
    return m;
  }
}
}  // namespace detail

/// Compile-time layout of the problem of mode M of problem description PD in formulation F
/// (the `P` of the tasks' rows<P>).
template <class PD, Formulation F, int M>
struct ModeTraits {
  using Tree = typename PD::Tree;
  using Contacts = typename PD::Contacts;
  using Mode = typename PD::Modes::template At<M>;
  static constexpr int mode = M;
  static constexpr Formulation formulation = F;
  static constexpr int NV = Tree::NV, NQ = Tree::NQ, NA = Tree::NV_ACTUATED, NP = Tree::NV_PASSIVE;
  static constexpr int NC = PD::Loops::NC;   ///< loop rows = λ_l variables
  static constexpr int NCT = Contacts::N;
  static constexpr int NFR = PD::Frames::N;
  static constexpr bool kReduced = F == Formulation::RD;
  static constexpr bool loop_accel = F == Formulation::FD && NC > 0;
  static constexpr int NVD = kReduced ? Tree::NV_BASE + Tree::NV_SERIAL : NV;  ///< acceleration variables
  static_assert(F != Formulation::Serial || NC == 0, "the serial WBC has no loops");
  static_assert(F != Formulation::DMC, "DMC solves a Serial problem on the serial description");

  static constexpr std::array<bool, std::size_t(NCT)> active = Mode::active;
  static constexpr int closed_dims = [] {
    int n = 0;
    for (int c = 0; c < NCT; ++c) n += active[std::size_t(c)] ? Contacts::dim[std::size_t(c)] : 0;
    return n;
  }();
  static constexpr int open_dims = [] {
    int n = 0;
    for (int c = 0; c < NCT; ++c) n += active[std::size_t(c)] ? 0 : Contacts::dim[std::size_t(c)];
    return n;
  }();
  static constexpr int NF = [] {  ///< pyramid coefficients of the closed contacts (eq. 15)
    int n = 0;
    for (int c = 0; c < NCT; ++c) n += active[std::size_t(c)] ? kPyramidEdges * Contacts::nvert[std::size_t(c)] : 0;
    return n;
  }();
  static constexpr int NX = NVD + NC + NF;                 ///< n_q of Table V
  static constexpr int N_LOOP_ROWS = loop_accel ? NC : 0;  ///< n_c of Table V
  static constexpr int IX_LL = NVD, IX_LC = NVD + NC;      ///< offsets of λ_l and λ_c in ξ
  /// First λ_c column of each contact, -1 if open.
  static constexpr std::array<int, std::size_t(NCT)> col = [] {
    std::array<int, std::size_t(NCT)> r{};
    int s = IX_LC;
    for (int c = 0; c < NCT; ++c) {
      r[std::size_t(c)] = active[std::size_t(c)] ? s : -1;
      if (active[std::size_t(c)]) s += kPyramidEdges * Contacts::nvert[std::size_t(c)];
    }
    return r;
  }();
  /// Velocity indices of the acceleration variables: all DoFs (FD, Serial) or base + serial (RD).
  static constexpr std::array<int, std::size_t(NVD)> vsel = [] {
    std::array<int, std::size_t(NVD)> r{};
    for (int i = 0; i < NVD; ++i) r[std::size_t(i)] = kReduced ? Tree::base_serial_v[std::size_t(i)] : i;
    return r;
  }();
  static constexpr std::array<int, std::size_t(NV)> v_to_x = [] {
    std::array<int, std::size_t(NV)> r{};
    for (auto& x : r) x = -1;
    for (int i = 0; i < NVD; ++i) r[std::size_t(vsel[std::size_t(i)])] = i;
    return r;
  }();
  static constexpr bool is_variable(int v) { return v_to_x[std::size_t(v)] >= 0; }
  static constexpr auto body_map = detail::problemBodyMap<PD>();
};

namespace detail {
/// E of e(ξ) = E ξ + (C + g) from H, J_l and the closed contacts' J_oᵀ W_c (size-independent).
SPWBC_NOINLINE inline void buildForceBalance(const TaskContext& c, const Scalar* H, Eigen::Map<Eigen::MatrixXd> E) {
  const CMatMap Hm(H, c.nv, c.nv);
  E.setZero();
  for (int j = 0; j < c.nvd; ++j) E.col(j) = Hm.col(c.vsel[j]);
  if (c.nc > 0) E.middleCols(c.ix_ll, c.nc) = -c.loopJ().transpose();
  for (int k = 0; k < c.ncontacts; ++k) {
    if (!c.contact_active[k]) continue;
    const int n = kPyramidEdges * c.contact_nvert[k];
    // coefficient-based product: a dynamic-size GEMM could allocate its blocking buffers
    E.middleCols(c.contact_col[k], n) = -(c.frameJ(c.contact_frame[k]).transpose().lazyProduct(c.wrenchMap(k)));
  }
}
}  // namespace detail

template <class PD, Formulation F, class Stack, int M>
class ModeProblem {
 public:
  using Traits = ModeTraits<PD, F, M>;
  using Tree = typename Traits::Tree;
  static constexpr int mode = M;
  static constexpr int NV = Traits::NV, NC = Traits::NC, NA = Traits::NA, NF = Traits::NF, NX = Traits::NX;
  static constexpr int NVD = Traits::NVD, NCT = Traits::NCT, IX_LL = Traits::IX_LL, IX_LC = Traits::IX_LC;
  static constexpr int N_LOOP_ROWS = Traits::N_LOOP_ROWS;
  using Hqp = typename Stack::template Hqp<Traits>;

  // ---- results of the last solve
  Vec<NX> xi = Vec<NX>::Zero();            ///< ξ*
  Vec<NV> vdot = Vec<NV>::Zero();          ///< v̇* (zeros at the non-variable DoFs: RD's parallel ones)
  Vec<NC> lambda_l = Vec<NC>::Zero();      ///< loop constraint forces
  Vec<NF> lambda_c = Vec<NF>::Zero();      ///< friction-pyramid coefficients
  Vec<NA> tau = Vec<NA>::Zero();           ///< τ_a = Π_a e(ξ*) (eq. 16), order Tree::actuated_v, unclamped
  Vec<NV> residual = Vec<NV>::Zero();      ///< e(ξ*) at the non-actuated rows (zero if exact)
  std::array<Force, std::size_t(NCT)> wrench{};  ///< per contact, world axes, about its frame origin
  qp::QpStatus status = qp::QpStatus::NotSolved;

  Hqp hqp;

  ModeProblem() {
    for (auto& w : wrench) w.setZero();
    E_.setZero();
  }
  ModeProblem(const ModeProblem&) = delete;
  ModeProblem& operator=(const ModeProblem&) = delete;

  /// Fills every level from the tick's context and the task objects, and solves (eq. 11).
  /// `tick` carries the tick's kinematics and references (layout fields are set here).
  template <class Tasks>
  qp::QpStatus solve(const TaskContext& tick, const Scalar* H, const Tasks& tasks, bool warm_start = true) {
    const TaskContext c = fill(tick, H, tasks);
    status = hqp.solve(warm_start);
    extract(c);
    return status;
  }

  /// Only fills the HQP's rows (E, every level, bounds), without solving: solve() = fill + HQP
  /// solve + extract. Returns the context with this problem's layout.
  template <class Tasks>
  TaskContext fill(const TaskContext& tick, const Scalar* H, const Tasks& tasks) {
    TaskContext c = tick;
    c.nvd = NVD;
    c.nx = NX;
    c.ix_ll = IX_LL;
    c.ix_lc = IX_LC;
    c.loop_accel = Traits::loop_accel;
    c.vsel = Traits::vsel.data();
    c.v_to_x = Traits::v_to_x.data();
    c.contact_active = active_;
    c.contact_col = Traits::col.data();
    c.E = E_.data();
    detail::buildForceBalance(c, H, Eigen::Map<Eigen::MatrixXd>(E_.data(), NV, NX));
    {
      VecRef lb(hqp.lb), ub(hqp.ub);
      lb.setConstant(-qp::kInf);
      ub.setConstant(qp::kInf);
    }
    staticFor<Stack::NL>([&](auto L) { fillLevel<L>(c, tasks); });
    return c;
  }

  /// E of e(ξ) = E ξ + (C + g), NV×NX (for tests and diagnostics).
  const Mat<NV, NX>& forceBalanceMatrix() const { return E_; }

 private:
  Mat<NV, NX> E_;
  Vec<NV> e_ = Vec<NV>::Zero();
  static constexpr auto active_arr_ = Traits::active;
  const bool* active_ = active_arr_.data();

  template <int L, class Tasks>
  void fillLevel(const TaskContext& c, const Tasks& tasks) {
    using Level = typename Stack::template LevelAt<L>;
    auto& lv = hqp.template level<L>();
    MatRef A(lv.A), D(lv.D);
    VecRef b(lv.b), lo(lv.lo), hi(lv.hi);
    A.setZero();
    b.setZero();
    D.setZero();
    lo.setZero();
    hi.setZero();
    int re = 0, ri = 0;
    staticFor<Level::N>([&](auto I) {
      const auto& t = std::get<Stack::first[std::size_t(L)] + I>(tasks);
      using T = std::remove_cvref_t<decltype(t)>;
      if constexpr (T::type == TaskType::Equality) {
        [[maybe_unused]] const int n = t.fill(c, A, b, re);
        eigen_assert(n == T::template rows<Traits> && "a task wrote another number of rows than rows<P>");
        re += T::template rows<Traits>;
      } else if constexpr (T::type == TaskType::Inequality) {
        [[maybe_unused]] const int n = t.fill(c, D, lo, hi, ri);
        eigen_assert(n == T::template rows<Traits> && "a task wrote another number of rows than rows<P>");
        ri += T::template rows<Traits>;
      } else {
        VecRef lb(hqp.lb), ub(hqp.ub);
        t.fill(c, lb, ub);
      }
    });
  }

  void extract(const TaskContext& c) {
    xi = hqp.solution();
    vdot.setZero();
    for (int j = 0; j < NVD; ++j) vdot(Traits::vsel[std::size_t(j)]) = xi(j);
    if constexpr (NC > 0) lambda_l = xi.template segment<NC>(IX_LL);
    if constexpr (NF > 0) lambda_c = xi.template tail<NF>();
    e_ = E_.lazyProduct(xi);  // coefficient-based: never allocates
    for (int i = 0; i < NV; ++i) e_(i) += c.nle[i];
    for (int i = 0; i < NA; ++i) tau(i) = e_(Tree::actuated_v[std::size_t(i)]);
    residual = e_;
    for (int i = 0; i < NA; ++i) residual(Tree::actuated_v[std::size_t(i)]) = 0;
    for (int k = 0; k < NCT; ++k) {
      const auto ks = std::size_t(k);
      wrench[ks].setZero();
      if (!Traits::active[ks]) continue;
      const int n = kPyramidEdges * c.contact_nvert[k];
      wrench[ks] = c.wrenchMap(k).lazyProduct(xi.segment(Traits::col[ks], n));
    }
  }
};

}  // namespace spwbc::wbc
