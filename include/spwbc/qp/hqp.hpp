#pragma once
// Hierarchical QP of eq. 11 (Liang et al. 2025, Sec. IV-A, after Bellicoso et al. 2016).
//
// Level i (i = 0, 1, ...) owns equality tasks A_i xi = b_i and inequality tasks
// lo_i <= D_i xi <= hi_i. With xi* the solution of levels < i and Z_{i-1} an orthonormal basis
// of N_{i-1} = null([A_0; ...; A_{i-1}]) (Z_{-1} = I), level i solves (eq. 11)
//
//   min_{z, r}  1/2 ||A_i (xi* + Z z) - b_i||^2 + 1/2 ||r||^2 + 1/2 eps ||z||^2
//   s.t.        lo_j <= D_j (xi* + Z z) + r_j* <= hi_j     for every j < i  (frozen slacks r_j*)
//               lo_i <= D_i (xi* + Z z) + r    <= hi_i     (own slacks r, minimised)
//               lb   <=      xi* + Z z         <= ub       (hard variable bounds, all levels)
//
// then xi* += Z z, r_i* = r, Z_i = Z_{i-1} * null(A_i Z_{i-1}). The slacks are explicit
// variables of the level QP (a block with identity Hessian, which the factorisation skips).
// Since Z is orthonormal, eps ||z||^2 = eps ||xi_i - xi_{i-1}||^2: the regularisation
// (HqpSettings::regularization, default 1e-8) is independent of the basis and makes every level
// QP strictly convex; it biases a level's task residual by O(eps ||step|| / sigma_min^2).
// Variable bounds (lb, ub) are hard, not slacked: they must hold at every level (they are the
// "simple bounds" of the friction coefficients; use rows of D for soft bounds).
// Levels >= 1 always have the feasible point z = 0, so only level 0 can be infeasible, and only
// through lb/ub (which are checked to be consistent), hence the HQP always has a solution.
//
// Usage:   static Hqp<62, Level<18, 24>, Level<6, 0>, Level<20, 0>> hqp;   // make it static/member
//          hqp.level<0>().A = ...; .b, .D, .lo, .hi;  hqp.lb / hqp.ub;  hqp.solve();
//          hqp.solution(), hqp.level<i>().slack, .status, .iterations, .rank
// solve() warm-starts every level QP from that level's working set of the previous call (rows
// are identified by level and row index, so the WBC's fixed row layout maps 1:1); reset() or
// solve(false) forgets them. All-zero rows (padding) are allowed anywhere. No heap in solve().
#include <spwbc/qp/dense_qp.hpp>
#include <spwbc/qp/status.hpp>
#include <spwbc/qp/storage.hpp>

#include <Eigen/Core>
#include <Eigen/Householder>
#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <utility>

namespace spwbc::qp {

/// Compile-time size of one priority level: NE equality rows, NI inequality rows.
template <int NE, int NI>
struct Level {
  static constexpr int kEq = NE;
  static constexpr int kIneq = NI;
};

/// Data of one priority level; the caller fills A, b, D, lo, hi (zero rows allowed).
template <int NV, int NE, int NI, bool Dyn>
struct HqpLevel {
  static constexpr int kEq = NE;
  static constexpr int kIneq = NI;
  Mat<NE, NV, Dyn> A;
  Vec<NE, Dyn> b;
  Mat<NI, NV, Dyn> D;
  Vec<NI, Dyn> lo, hi;
  // ---- results of the last solve()
  Vec<NI, Dyn> slack;  ///< r_i*: lo <= D xi + r <= hi at the final xi (eq. 11)
  QpStatus status = QpStatus::NotSolved;
  int iterations = 0;      ///< active-set changes of this level's QP
  int rank = 0;            ///< rank of A_i N_{i-1} (not computed for the last level)
  int nullspace_dim = 0;   ///< dim N_i after this level
  int num_variables = 0;   ///< dim N_{i-1}: size of z at this level

  HqpLevel() {
    detail::allocate(A, NE, NV);
    detail::allocate(b, NE);
    detail::allocate(D, NI, NV);
    detail::allocate(lo, NI);
    detail::allocate(hi, NI);
    detail::allocate(slack, NI);
    A.setZero();
    b.setZero();
    D.setZero();
    lo.setConstant(-kInf);
    hi.setConstant(kInf);
    slack.setZero();
  }
};

struct HqpSettings {
  double regularization = 1e-8;  ///< eps of eq. 11 as realised here (see header comment)
  double rank_tol = 1e-9;        ///< relative tolerance for rank(A_i N_{i-1}) (pivoted QR)
  double zero_row_tol = 1e-10;   ///< projected row D_j Z counts as zero below tol * ||D_j row||
  QpSettings qp;                 ///< settings of every level QP
};

template <int NV, bool Dyn, class... Levels>
class HqpT {
  static_assert(sizeof...(Levels) >= 1, "Hqp needs at least one level");
  static_assert(NV > 0, "Hqp needs at least one variable");

 public:
  static constexpr int kNumVariables = NV;
  static constexpr int kNumLevels = static_cast<int>(sizeof...(Levels));
  static constexpr int kMaxEq = std::max({Levels::kEq...});
  static constexpr int kMaxIneq = std::max({Levels::kIneq...});
  static constexpr int kSumIneq = (0 + ... + Levels::kIneq);
  static constexpr int kQpVars = NV + kMaxIneq;
  static constexpr int kQpRows = kSumIneq + NV;
  using LevelQp = DenseQp<kQpVars, 0, kQpRows, Dyn>;
  using Levels_t = std::tuple<HqpLevel<NV, Levels::kEq, Levels::kIneq, Dyn>...>;

  Vec<NV, Dyn> lb, ub;  ///< hard variable bounds (default +-inf)
  HqpSettings settings;

  HqpT() {
    detail::allocate(lb, NV);
    detail::allocate(ub, NV);
    detail::allocate(xi_, NV);
    detail::allocate(Z_, NV, NV);
    detail::allocate(B_, kMaxEq, NV);
    detail::allocate(c_, kMaxEq);
    detail::allocate(qr_, NV, kMaxEq);
    detail::allocate(tau_, kMaxEq);
    detail::allocate(work_, NV + kMaxEq + 1);
    detail::allocate(dv_, kMaxIneq);
    lb.setConstant(-kInf);
    ub.setConstant(kInf);
    xi_.setZero();
    Z_.setZero();
    B_.setZero();
    c_.setZero();
    qr_.setZero();
    tau_.setZero();
    work_.setZero();
    dv_.setZero();
    reset();
  }
  HqpT(const HqpT&) = delete;
  HqpT& operator=(const HqpT&) = delete;

  template <int I>
  auto& level() { return std::get<I>(levels_); }
  template <int I>
  const auto& level() const { return std::get<I>(levels_); }

  /// Forget the warm-start working sets.
  void reset() {
    for (auto& w : ws_) w.fill(Side::Inactive);
  }

  /// Solves eq. 11 level by level. warm_start: start each level QP from its previous working set.
  /// Returns Optimal, or the status of the first level that failed (the solution then holds the
  /// result of the levels above it, which is finite).
  QpStatus solve(bool warm_start = true) {
    status_ = QpStatus::Optimal;
    failed_level_ = -1;
    total_iterations_ = 0;
    xi_.setZero();
    if (lb.array().isNaN().any() || ub.array().isNaN().any()) return finish(QpStatus::NonFiniteInput, 0);
    for (int j = 0; j < NV; ++j) {
      if (lb(j) > ub(j) || lb(j) == kInf || ub(j) == -kInf) return finish(QpStatus::InvalidBounds, 0);
    }
    xi_.setZero();
    k_ = NV;
    z_identity_ = true;
    solveLevels(warm_start, std::make_index_sequence<sizeof...(Levels)>{});
    return status_;
  }

  QpStatus status() const { return status_; }
  int failedLevel() const { return failed_level_; }
  const Vec<NV, Dyn>& solution() const { return xi_; }
  int totalIterations() const { return total_iterations_; }
  /// Orthonormal basis of the null space after the last solved level (first nullspaceDim() columns).
  auto nullspaceBasis() const { return Z_.leftCols(k_); }
  int nullspaceDim() const { return k_; }

 private:
  QpStatus finish(QpStatus s, int lvl) {
    if (status_ == QpStatus::Optimal) {
      status_ = s;
      failed_level_ = lvl;
    }
    return status_;
  }

  template <std::size_t... Is>
  void solveLevels(bool warm, std::index_sequence<Is...>) {
    // Stop at the first failing level (short-circuit fold).
    (void)((solveLevel<static_cast<int>(Is)>(warm) && ...));
  }

  template <int I>
  static constexpr int rowOffset() {
    constexpr std::array<int, sizeof...(Levels)> sizes{Levels::kIneq...};
    int o = 0;
    for (int j = 0; j < I; ++j) o += sizes[static_cast<std::size_t>(j)];
    return o;
  }

  template <std::size_t... Js>
  void appendAllHard([[maybe_unused]] int k, [[maybe_unused]] int& row, std::index_sequence<Js...>) {
    (appendHardRowsCompact<static_cast<int>(Js)>(k, row), ...);
  }

  // Appends the rows of level J (< I) as hard rows with frozen slacks r_J* (eq. 11), skipping
  // rows that are constant on the current null space (their value is fixed and feasible).
  template <int J>
  void appendHardRowsCompact(int k, int& row) {
    auto& lv = std::get<J>(levels_);
    constexpr int mi = std::tuple_element_t<static_cast<std::size_t>(J), Levels_t>::kIneq;
    if constexpr (mi > 0) {
      auto& C = qp_.C;
      const int first = row;
      if (z_identity_) {
        C.block(first, 0, mi, k) = lv.D;
      } else {
        C.block(first, 0, mi, k).noalias() = lv.D * Z_.leftCols(k);
      }
      dv_.head(mi).noalias() = lv.D * xi_;
      for (int t = 0; t < mi; ++t) {
        const double full = lv.D.row(t).norm();
        const int src = first + t;
        const double proj = C.row(src).head(k).norm();
        if (!(full > 0.0) || !(proj > settings.zero_row_tol * full)) continue;  // constant row
        if (row != src) C.row(row).head(k) = C.row(src).head(k);
        const double shift = lv.slack(t) + dv_(t);
        qp_.lo(row) = lv.lo(t) - shift;
        qp_.hi(row) = lv.hi(t) - shift;
        row_id_[static_cast<std::size_t>(row)] = rowOffset<J>() + t;
        ++row;
      }
    }
  }

  template <int I>
  bool solveLevel(bool warm) {
    auto& lv = std::get<I>(levels_);
    constexpr int me = std::tuple_element_t<static_cast<std::size_t>(I), Levels_t>::kEq;
    constexpr int mi = std::tuple_element_t<static_cast<std::size_t>(I), Levels_t>::kIneq;
    const int k = k_;
    lv.num_variables = k;
    lv.iterations = 0;
    lv.rank = 0;
    if (!lv.A.allFinite() || !lv.b.allFinite() || !lv.D.allFinite() || lv.lo.array().isNaN().any() ||
        lv.hi.array().isNaN().any()) {
      lv.status = QpStatus::NonFiniteInput;
      finish(lv.status, I);
      return false;
    }
    for (int t = 0; t < mi; ++t) {
      if (lv.lo(t) > lv.hi(t) || lv.lo(t) == kInf || lv.hi(t) == -kInf) {
        lv.status = QpStatus::InvalidBounds;
        finish(lv.status, I);
        return false;
      }
    }
    // B = A_i Z, c = b_i - A_i xi*  (eq. 11 objective in z)
    if constexpr (me > 0) {
      if (z_identity_) {
        B_.topRows(me) = lv.A;
      } else {
        B_.topLeftCorner(me, k).noalias() = lv.A * Z_.leftCols(k);
      }
      c_.head(me) = lv.b;
      c_.head(me).noalias() -= lv.A * xi_;
    }
    const int nq = k + mi;
    if (nq > 0) {
      auto& qp = qp_;
      qp.setDimensions(nq, 0, kQpRows);
      // Hessian [B^T B + eps I, 0; 0, I], gradient [-B^T c; 0]
      if constexpr (me > 0) {
        qp.H.topLeftCorner(k, k).noalias() = B_.topLeftCorner(me, k).transpose() * B_.topLeftCorner(me, k);
        qp.g.head(k).noalias() = -B_.topLeftCorner(me, k).transpose() * c_.head(me);
      } else {
        qp.H.topLeftCorner(k, k).setZero();
        qp.g.head(k).setZero();
      }
      qp.H.topLeftCorner(k, k).diagonal().array() += settings.regularization;
      if constexpr (mi > 0) {
        qp.H.block(k, 0, mi, k).setZero();
        qp.H.block(0, k, k, mi).setZero();
        qp.H.block(k, k, mi, mi).setIdentity();
        qp.g.segment(k, mi).setZero();
      }
      qp.setIdentityTail(mi);
      qp.settings = settings.qp;
      qp.settings.hessian_regularization = 0.0;
      // Rows: hard rows of higher levels, then bounds (levels with Z != I), then own soft rows.
      int row = 0;
      appendAllHard(k, row, std::make_index_sequence<static_cast<std::size_t>(I)>{});
      qp.lb.head(nq).setConstant(-kInf);
      qp.ub.head(nq).setConstant(kInf);
      if (z_identity_) {
        qp.lb.head(NV) = lb;
        qp.ub.head(NV) = ub;
      } else {
        for (int v = 0; v < NV; ++v) {
          if (lb(v) == -kInf && ub(v) == kInf) continue;
          if (!(Z_.row(v).head(k).norm() > settings.zero_row_tol)) continue;  // fixed by equalities
          qp.C.row(row).head(k) = Z_.row(v).head(k);
          qp.lo(row) = lb(v) - xi_(v);
          qp.hi(row) = ub(v) - xi_(v);
          row_id_[static_cast<std::size_t>(row)] = kSumIneq + v;
          ++row;
        }
      }
      const int hard_rows = row;
      if constexpr (mi > 0) {
        if (z_identity_) {
          qp.C.block(row, 0, mi, k) = lv.D;
        } else {
          qp.C.block(row, 0, mi, k).noalias() = lv.D * Z_.leftCols(k);
        }
        dv_.head(mi).noalias() = lv.D * xi_;
        for (int t = 0; t < mi; ++t) {
          qp.lo(row + t) = lv.lo(t) - dv_(t);
          qp.hi(row + t) = lv.hi(t) - dv_(t);
          row_id_[static_cast<std::size_t>(row + t)] = rowOffset<I>() + t;
        }
        row += mi;
      }
      if (hard_rows > 0) qp.C.block(0, k, hard_rows, mi).setZero();
      if constexpr (mi > 0) qp.C.block(hard_rows, k, mi, mi).setIdentity();
      qp.setDimensions(nq, 0, row);
      qp.setIdentityTail(mi);

      QpStatus st;
      if (warm) {
        auto& w = qp_ws_;
        auto& mine = ws_[static_cast<std::size_t>(I)];
        w.clear();
        for (int r = 0; r < row; ++r) w.ineq[static_cast<std::size_t>(r)] = mine[static_cast<std::size_t>(row_id_[static_cast<std::size_t>(r)])];
        if (z_identity_) {
          for (int v = 0; v < NV; ++v) w.bound[static_cast<std::size_t>(v)] = mine[static_cast<std::size_t>(kSumIneq + v)];
        }
        st = qp.solve(w);
      } else {
        st = qp.solve();
      }
      // Remember the working set keyed by (level, row) / bound index.
      {
        auto& mine = ws_[static_cast<std::size_t>(I)];
        mine.fill(Side::Inactive);
        const auto& w = qp.workingSet();
        for (int r = 0; r < row; ++r) mine[static_cast<std::size_t>(row_id_[static_cast<std::size_t>(r)])] = w.ineq[static_cast<std::size_t>(r)];
        if (z_identity_) {
          for (int v = 0; v < NV; ++v) mine[static_cast<std::size_t>(kSumIneq + v)] = w.bound[static_cast<std::size_t>(v)];
        }
      }
      lv.status = st;
      lv.iterations = qp.iterations();
      total_iterations_ += qp.iterations();
      if (st != QpStatus::Optimal) {
        finish(st, I);
        return false;
      }
      // xi* += Z z
      if (k > 0) {
        if (z_identity_) {
          xi_ += qp.x().head(NV);
        } else {
          xi_.noalias() += Z_.leftCols(k) * qp.x().head(k);
        }
      }
    } else {
      lv.status = QpStatus::Optimal;
    }
    // Slacks at the final point: r = proj_[lo,hi](D xi) - D xi (the QP's r, computed exactly).
    if constexpr (mi > 0) {
      dv_.head(mi).noalias() = lv.D * xi_;
      for (int t = 0; t < mi; ++t) {
        const double v = dv_(t);
        lv.slack(t) = std::clamp(v, lv.lo(t), lv.hi(t)) - v;
      }
    }
    // Null space update N_i = N_{i-1} null(A_i N_{i-1}) by pivoted Householder QR of B^T.
    if constexpr (me > 0) {
      if (I + 1 < kNumLevels && k > 0) {
        if (z_identity_) {
          Z_.setIdentity();
          z_identity_ = false;
        }
        const int rank = nullspaceUpdate(me, k);
        lv.rank = rank;
        k_ = k - rank;
      }  // the last level's rank is not needed (and not computed: rank stays 0)
    }
    lv.nullspace_dim = k_;
    return true;
  }

  // Householder QR with column pivoting of B^T (k x me) in qr_; returns the numerical rank.
  int householderQr(int me, int k) {
    qr_.topLeftCorner(k, me) = B_.topLeftCorner(me, k).transpose();
    double maxnorm = 0.0;
    for (int j = 0; j < me; ++j) maxnorm = std::fmax(maxnorm, qr_.col(j).head(k).norm());
    const double tol = settings.rank_tol * maxnorm;
    const int steps = std::min(k, me);
    int rank = 0;
    for (int j = 0; j < steps; ++j) {
      int p = j;
      double best = -1.0;
      for (int c = j; c < me; ++c) {
        const double nrm = qr_.col(c).segment(j, k - j).squaredNorm();
        if (nrm > best) {
          best = nrm;
          p = c;
        }
      }
      if (!(std::sqrt(best) > tol) || maxnorm == 0.0) break;
      if (p != j) qr_.col(j).head(k).swap(qr_.col(p).head(k));
      double beta = 0.0;
      auto col = qr_.col(j).segment(j, k - j);
      col.makeHouseholderInPlace(tau_(j), beta);
      qr_(j, j) = beta;
      if (j + 1 < me && k - j > 1) {
        qr_.block(j, j + 1, k - j, me - j - 1)
            .applyHouseholderOnTheLeft(qr_.col(j).segment(j + 1, k - j - 1), tau_(j), work_.data());
      } else if (j + 1 < me) {
        qr_.block(j, j + 1, 1, me - j - 1) *= (1.0 - tau_(j));
      }
      ++rank;
    }
    return rank;
  }
  int nullspaceUpdate(int me, int k) {
    const int rank = householderQr(me, k);
    // Z <- Z H_0 H_1 ... H_{rank-1}; the trailing k - rank columns span N_i.
    for (int j = 0; j < rank; ++j) {
      if (k - j > 1) {
        Z_.block(0, j, NV, k - j).applyHouseholderOnTheRight(qr_.col(j).segment(j + 1, k - j - 1), tau_(j), work_.data());
      } else {
        Z_.col(j) *= (1.0 - tau_(j));
      }
    }
    for (int j = 0; j < k - rank; ++j) Z_.col(j) = Z_.col(j + rank);
    return rank;
  }

  Levels_t levels_;
  LevelQp qp_;
  typename LevelQp::WorkingSetType qp_ws_;
  std::array<std::array<Side, static_cast<std::size_t>(kSumIneq + NV)>, sizeof...(Levels)> ws_{};
  std::array<int, static_cast<std::size_t>(kQpRows)> row_id_{};
  Vec<NV, Dyn> xi_;
  Mat<NV, NV, Dyn> Z_;
  Mat<kMaxEq, NV, Dyn> B_;
  Vec<kMaxEq, Dyn> c_;
  Mat<NV, kMaxEq, Dyn> qr_;
  Vec<kMaxEq, Dyn> tau_;
  Vec<NV + kMaxEq + 1, Dyn> work_;
  Vec<kMaxIneq, Dyn> dv_;
  int k_ = NV;
  bool z_identity_ = true;
  QpStatus status_ = QpStatus::NotSolved;
  int failed_level_ = -1;
  int total_iterations_ = 0;
};

/// Fixed-size hierarchical QP (the default; no heap).
template <int NV, class... Levels>
using Hqp = HqpT<NV, false, Levels...>;
/// Same algorithm on Eigen::MatrixXd storage (allocates in the constructor only).
template <int NV, class... Levels>
using HqpDynamic = HqpT<NV, true, Levels...>;

}  // namespace spwbc::qp
