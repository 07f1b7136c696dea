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
// then xi* += Z z, r_i* = r, Z_i = Z_{i-1} * null(A_i Z_{i-1}) (kept as a product of the levels'
// compact-WY reflector factors, formed explicitly only when a level's active-set QP needs it;
// docs/qp.md). The slacks are explicit
// variables of the level QP (a block with identity Hessian, which the factorisation skips).
// Since Z is orthonormal, eps ||z||^2 = eps ||xi_i - xi_{i-1}||^2: the regularisation
// (HqpSettings::regularization, default 1e-8, must be > 0; 1e-12 works) is independent of the
// basis and makes every level QP strictly convex; it is a tie-breaker: the level QP's Cholesky
// factor comes from a QR factorisation of [A_i Z; sqrt(eps) I] (Givens row updates), so
// rank-deficient tasks are handled by the factorisation with the conditioning of A_i Z, not of
// Z^T A_i^T A_i Z + eps I. It biases a level's task residual by O(eps ||step|| / sigma_min^2).
// Work is bounded: HqpSettings::qp.max_iterations per level and max_total_iterations per solve;
// hitting either gives MaxIterations at that level.
// Variable bounds (lb, ub) are hard, not slacked: they must hold at every level (they are the
// "simple bounds" of the friction coefficients; use rows of D for soft bounds).
// Levels >= 1 always have the feasible point z = 0, so only level 0 can be infeasible, and only
// through lb/ub (which are checked to be consistent), hence the HQP always has a solution. The
// shifted bounds of the hard rows are widened to include 0 where roundoff (or the feasibility
// tolerance of the level above) would put z = 0 marginally outside them.
//
// Usage:   static Hqp<62, Level<18, 24>, Level<6, 0>, Level<20, 0>> hqp;   // make it static/member
//          hqp.level<0>().A = ...; .b, .D, .lo, .hi;  hqp.lb / hqp.ub;  hqp.solve();
//          hqp.solution(), hqp.level<i>().slack, .status, .iterations, .rank
// solve() warm-starts every level QP from that level's working set of the previous call (rows
// are identified by level and row index, so the WBC's fixed row layout maps 1:1); reset() or
// solve(false) forgets them. All-zero rows (padding) are allowed anywhere. No heap in solve().
//
// Compile time: Hqp<NV, Level...> and HqpLevel only own fixed-size storage; the algorithm is
// the size-independent detail::HqpCore (on Eigen::Map views, driving detail::DenseQpCore), so
// each additional distinct HQP size costs almost nothing to compile.
#include <spwbc/qp/dense_qp.hpp>
#include <spwbc/qp/status.hpp>
#include <spwbc/qp/storage.hpp>
#include <spwbc/qp/working_set_lsq.hpp>

#include <Eigen/Core>
#include <Eigen/Householder>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <tuple>
#include <utility>

namespace spwbc::qp {

/// Compile-time size of one priority level: NE equality rows, NI inequality rows.
template <int NE, int NI>
struct Level {
  static constexpr int kEq = NE;
  static constexpr int kIneq = NI;
};

/// Per-level results of the last solve() (base of HqpLevel).
struct HqpLevelResults {
  QpStatus status = QpStatus::NotSolved;
  int iterations = 0;      ///< active-set changes of this level's QP
  int rank = 0;            ///< rank of A_i N_{i-1} (not computed for the last level)
  int nullspace_dim = 0;   ///< dim N_i after this level
  int num_variables = 0;   ///< dim N_{i-1}: size of z at this level
};

/// Data of one priority level; the caller fills A, b, D, lo, hi (zero rows allowed).
template <int NV, int NE, int NI, bool Dyn>
struct HqpLevel : HqpLevelResults {
  static constexpr int kEq = NE;
  static constexpr int kIneq = NI;
  Mat<NE, NV, Dyn> A;
  Vec<NE, Dyn> b;
  Mat<NI, NV, Dyn> D;
  Vec<NI, Dyn> lo, hi;
  // ---- results of the last solve() (plus those of HqpLevelResults)
  Vec<NI, Dyn> slack;  ///< r_i*: lo <= D xi + r <= hi at the final xi (eq. 11)

  HqpLevel() {
    detail::allocate(A, NE, NV);
    detail::allocate(b, NE);
    detail::allocate(D, NI, NV);
    detail::allocate(lo, NI);
    detail::allocate(hi, NI);
    detail::allocate(slack, NI);
    detail::fillValue(A, 0.0);
    detail::fillValue(b, 0.0);
    detail::fillValue(D, 0.0);
    detail::fillValue(lo, -kInf);
    detail::fillValue(hi, kInf);
    detail::fillValue(slack, 0.0);
  }
};

struct HqpSettings {
  double regularization = 1e-8;  ///< eps of eq. 11 as realised here (see header comment)
  double rank_tol = 1e-9;        ///< relative tolerance for rank(A_i N_{i-1}) (pivoted QR)
  double zero_row_tol = 1e-10;   ///< projected row D_j Z counts as zero below tol * ||D_j row||
  /// Budget of active-set changes of one solve() over all levels (each level also has
  /// qp.max_iterations); reaching either gives QpStatus::MaxIterations at that level.
  int max_total_iterations = 2000;
  /// Hot start (solve(true) only): each level first solves its QP with the previous call's
  /// working set as equalities (working_set_lsq.hpp) and keeps that solution when it passes the
  /// level QP's KKT check at qp.kkt_tol; otherwise (or with false) the level runs the warm-started
  /// active-set QP.
  bool hot_start = true;
  /// Repairs the hot start may make at one level before it falls back to the active-set QP: a
  /// failed check is repaired by changing the working set at every defect it found at once (a
  /// multiplier of the wrong sign: drop that row or bound; a violated row or bound: add it, as a
  /// primal-dual active-set step) and the level is solved again.
  int hot_repairs = 3;
  /// A failed check is repaired only when it finds at most this many wrong-sign multipliers and
  /// violated rows or bounds together (more are a different working set: the active-set QP's work).
  int hot_repair_candidates = 4;
  QpSettings qp;                 ///< settings of every level QP
};

namespace detail {

/// Views of one level's data and results.
struct HqpLevelView {
  MatView A, D;
  double *b = nullptr, *lo = nullptr, *hi = nullptr, *slack = nullptr;
  int me = 0, mi = 0, row_offset = 0;
  HqpLevelResults* res = nullptr;
};

/// Eq. 11 level by level on views of an Hqp's storage. Not a user type.
class HqpCore {
 public:
  int nv = 0, num_levels = 0, sum_ineq = 0;
  double *lb = nullptr, *ub = nullptr, *xi = nullptr;
  MatView Z, qr;
  /// B = A_i Z (me x k) and c = b_i - A_i xi* (me): the top rows of the hot start's objective
  /// [M; m] (Mw, mvec), whose active soft rows hotSolve() appends below them.
  MatView B;
  double *c = nullptr, *tau = nullptr, *work = nullptr, *dv = nullptr;
  Side* ws = nullptr;  ///< num_levels x (sum_ineq + nv), row-major by level
  int* row_id = nullptr;
  int* qr_perm = nullptr;  ///< me: the column order of the pivoted QR in qr (householderQr)
  double* qr_norms = nullptr;  ///< 2 me: its column norms (householderQr)
  const HqpLevelView* levels = nullptr;
  DenseQpCore* qp = nullptr;
  QpSettings* qp_settings = nullptr;  ///< the level QP's settings (budget set per level)
  const HqpSettings* settings = nullptr;
  // hot start (working_set_lsq.hpp): objective rows M, m (B, c on top); solution, multipliers, scratch
  WorkingSetLsq* lsq = nullptr;
  MatView Mw;
  double *mvec = nullptr, *zhot = nullptr, *uhot = nullptr, *ehot = nullptr, *rd = nullptr, *ab = nullptr;
  double *xnew = nullptr, *dnew = nullptr, *prow = nullptr;  ///< lazy hard rows: xi* + Z z, D_j of it, one projected row
  signed char* in_qp = nullptr;  ///< lazy hard rows: sum_ineq + nv flags, the hard row / bound key is in the level QP
  int *free_idx = nullptr, *act_row = nullptr;
  Side *act_side = nullptr, *row_side = nullptr, *fixed_side = nullptr;

  int k_ = 0;
  int hot_levels_ = 0;
  int hot_changes_ = 0;  ///< working-set changes of the last hotSolve()
  /// A change of the hot start's working set (hotAttempt): side Inactive drops row / bound
  /// `index`, otherwise it is added on that side.
  struct HotChange {
    enum Kind { Row, Bound, Lazy } kind = Row;  ///< Lazy: add a hard row not yet in the level QP (its key)
    int index = -1;
    Side side = Side::Inactive;
  };
  HotChange* changes = nullptr;  ///< the repair of the last failed hotAttempt(): nch_ changes (capacity cap_changes)
  int nch_ = 0, cap_changes = 0;
  bool z_identity_ = true;
  /// Product form of Z: Z = Q_0(:, r_0:k_0) Q_1(:, r_1:k_1) ... over the null-space updates of
  /// rank r_f > 0 so far (nfac_ of them), each Q_f = I - V_f T_f V_f^T the compact WY form of that
  /// level's reflectors (k_f x r_f), stored as V_f and U_f = T_f V_f(r_f:k_f, :)^T. The explicit
  /// Z (the view Z) is formed only when a level needs it (ensureZ); zmat_ factors are in it.
  struct NullFactor {
    int k = 0, r = 0;
    MatView V, U;
  };
  NullFactor* fac = nullptr;  ///< capacity num_levels - 1
  int nfac_ = 0, zmat_ = 0;
  bool zexplicit_ = false;
  double *zy = nullptr, *tvec = nullptr;  ///< Z z (nv entries); U_f w (kMaxEq)
  bool lazy_ = false;            ///< the current level's hot start keeps inactive hard rows out of its QP
  int level_ = 0;                ///< the level being solved (solveLevel)
  int qr_rank_ = -1;  ///< rank of the current level's householderQr, -1: not factorised yet
  QpStatus status_ = QpStatus::NotSolved;
  int failed_level_ = -1;
  int total_iterations_ = 0;

  void reset() { std::fill_n(ws, num_levels * (sum_ineq + nv), Side::Inactive); }

  QpStatus solve(bool warm_start) {
    status_ = QpStatus::Optimal;
    failed_level_ = -1;
    total_iterations_ = 0;
    hot_levels_ = 0;
    std::fill_n(xi, nv, 0.0);
    for (int j = 0; j < nv; ++j) {
      if (std::isnan(lb[j]) || std::isnan(ub[j])) return finish(QpStatus::NonFiniteInput, 0);
    }
    for (int j = 0; j < nv; ++j) {
      if (lb[j] > ub[j] || lb[j] == kInf || ub[j] == -kInf) return finish(QpStatus::InvalidBounds, 0);
    }
    k_ = nv;
    z_identity_ = true;
    nfac_ = 0;
    zmat_ = 0;
    zexplicit_ = false;
    for (int i = 0; i < num_levels; ++i) {
      if (!solveLevel(i, warm_start)) break;
    }
    return status_;
  }

  /// Forms the explicit Z (first k_ columns of the view Z) from the product form.
  void ensureZ() {
    MatMap Zm = Z.map();
    if (!zexplicit_) {
      if (nfac_ == 0) {
        Zm.topLeftCorner(nv, nv).setIdentity();
        zmat_ = 0;
      } else {  // Q_0(:, r_0:) = I(:, r_0:) - V_0 U_0
        const NullFactor& f = fac[0];
        const int kc = f.k - f.r;
        Zm.topLeftCorner(nv, kc).noalias() = -f.V.map().topLeftCorner(f.k, f.r) * f.U.map().topLeftCorner(f.r, kc);
        for (int j = 0; j < kc; ++j) Zm(f.r + j, j) += 1.0;
        zmat_ = 1;
      }
      zexplicit_ = true;
    }
    if (zmat_ < nfac_) applyFactors(Z.data, nv, Z.stride, zmat_);
    zmat_ = nfac_;
  }

 private:
  bool zCurrent() const { return zexplicit_ && zmat_ == nfac_; }
  // X (m rows, column-major at data with outer stride; >= nv columns of capacity) holding
  // X Z_{f0} (k_{f0} columns) <- X Z in its first k_ columns, factor by factor:
  // (X Q_f)(:, r_f:k_f) = X(:, r_f:k_f) - (X V_f) U_f, the result moving r_f columns right each time.
  void applyFactors(double* data, int m, int stride, int f0) {
    MatMap W = lsq->wy.W.map();
    if (m > W.rows()) {  // in blocks of the workspace's rows
      for (int r0 = 0; r0 < m; r0 += static_cast<int>(W.rows())) applyFactors(data + r0, std::min(m - r0, static_cast<int>(W.rows())), stride, f0);
      return;
    }
    MatMap X(data, m, nv, Eigen::OuterStride<>(stride));
    int off = 0;
    for (int i = f0; i < nfac_; ++i) {
      const NullFactor& f = fac[i];
      auto Wb = W.topLeftCorner(m, f.r);
      Wb.noalias() = X.block(0, off, m, f.k) * f.V.map().topLeftCorner(f.k, f.r);
      X.block(0, off + f.r, m, f.k - f.r).noalias() -= Wb * f.U.map().topLeftCorner(f.r, f.k - f.r);
      off += f.r;
    }
    if (off > 0) {
      for (int j = 0; j < k_; ++j) X.col(j) = X.col(j + off);
    }
  }
  // X (m x nv at data, outer stride) <- X Z in its first k_ columns: by the explicit Z when it is
  // current, otherwise through the factors.
  void projectInPlace(double* data, int m, int stride) {
    if (zCurrent()) {
      MatMap W = lsq->wy.W.map();
      const int cap = static_cast<int>(W.rows());
      for (int r0 = 0; r0 < m; r0 += cap) {  // in blocks of the workspace's rows
        const int mm = std::min(m - r0, cap);
        MatMap X(data + r0, mm, nv, Eigen::OuterStride<>(stride));
        W.topLeftCorner(mm, k_).noalias() = X * Z.map().leftCols(k_);
        X.leftCols(k_) = W.topLeftCorner(mm, k_);
      }
    } else {
      applyFactors(data, m, stride, 0);
    }
  }
  // zy = Z z (nv entries) for z (k_ entries): Q_f(:, r_f:) w = [0; w] - V_f (U_f w), last factor first.
  void multiplyZ(const double* z) {
    VecMap y = vmap(zy, nv);
    if (zCurrent()) {
      y.noalias() = Z.map().leftCols(k_) * Eigen::Map<const Eigen::VectorXd>(z, k_);
      return;
    }
    int off = nv - k_;
    std::copy_n(z, k_, zy + off);
    for (int i = nfac_ - 1; i >= 0; --i) {
      const NullFactor& f = fac[i];
      const int kc = f.k - f.r;
      VecMap t = vmap(tvec, f.r);
      t.noalias() = f.U.map().topLeftCorner(f.r, kc) * y.segment(off, kc);
      off -= f.r;
      y.segment(off, f.r).setZero();
      y.segment(off, f.k).noalias() -= f.V.map().topLeftCorner(f.k, f.r) * t;
    }
  }

  QpStatus finish(QpStatus s, int lvl) {
    if (status_ == QpStatus::Optimal) {
      status_ = s;
      failed_level_ = lvl;
    }
    return status_;
  }
  Side* levelWs(int i) const { return ws + static_cast<std::ptrdiff_t>(i) * (sum_ineq + nv); }
  // Remembers a level's working set keyed by (level, row) / bound index: the sides of its `rows`
  // QP rows and, while Z = I, of its simple bounds (rows not in this call's QP are forgotten).
  void storeWorkingSet(Side* mine, int rows, const Side* row_sides, const Side* bound_sides) const {
    std::fill_n(mine, sum_ineq + nv, Side::Inactive);
    for (int r = 0; r < rows; ++r) mine[row_id[r]] = row_sides[r];
    if (z_identity_) {
      for (int v = 0; v < nv; ++v) mine[sum_ineq + v] = bound_sides[v];
    }
  }

  // Appends the rows of level j (< current) as hard rows with frozen slacks r_j* (eq. 11),
  // skipping rows that are constant on the current null space (their value is fixed and feasible).
  void appendHardRowsCompact(const HqpLevelView& lv, int k, int& row) {
    const int mi = lv.mi;
    if (mi == 0) return;
    MatMap Cm = qp->C.map();
    const MatMap Dm = lv.D.map(), Zm = Z.map();
    const int first = row;
    if (z_identity_) {
      Cm.block(first, 0, mi, k) = Dm;
    } else {
      Cm.block(first, 0, mi, k).noalias() = Dm * Zm.leftCols(k);
    }
    for (int t = 0; t < mi; ++t) keepHardRow(lv.row_offset + t, first + t, k, row);
  }
  // Row src (>= row) of C holds hard row `key` projected on the null space (k entries). Unless the
  // row is constant there (a row of D_j with ||D_j Z|| <= zero_row_tol ||D_j||, or a bound row with
  // ||Z(v,:)|| <= zero_row_tol: its value is fixed and feasible, it is not in the level QP), it is
  // moved to row `row` with its bounds shifted by xi* (and the frozen slack), widened to contain
  // z = 0, and row advances. (z = 0 satisfies them in exact arithmetic; keeping it feasible under
  // roundoff stops a dependent, slightly violated row from being reported as Infeasible.)
  void keepHardRow(int key, int src, int k, int& row) {
    DenseQpCore& q = *qp;
    MatMap Cm = q.C.map();
    const double proj = Cm.row(src).head(k).norm();
    double lo = 0.0, hi = 0.0;
    if (key < sum_ineq) {
      const HqpLevelView& lv = rowLevel(key);
      const int t = key - lv.row_offset;
      const auto Dt = lv.D.map().row(t);
      const double full = Dt.norm();
      if (!(full > 0.0) || !(proj > settings->zero_row_tol * full)) return;
      const double shift = lv.slack[t] + Dt.dot(vmap(xi, nv));
      lo = std::fmin(lv.lo[t] - shift, 0.0);
      hi = std::fmax(lv.hi[t] - shift, 0.0);
    } else {
      const int v = key - sum_ineq;
      if (!(proj > settings->zero_row_tol)) return;  // fixed by the equalities
      lo = std::fmin(lb[v] - xi[v], 0.0);
      hi = std::fmax(ub[v] - xi[v], 0.0);
    }
    if (row != src) Cm.row(row).head(k) = Cm.row(src).head(k);
    q.lo[row] = lo;
    q.hi[row] = hi;
    row_id[row] = key;
    in_qp[key] = 1;
    ++row;
  }
  // The rows of level I's QP (nq = k + mi variables, q.C / lo / hi / lb / ub, row_id): hard rows
  // of the levels above and bound rows (Z != I), their count in hard_rows; then the simple bounds
  // (Z = I) and the level's own soft rows. Returns the number of rows. lazy (the hot start's lazy
  // hard rows): of the hard rows, only those active in the working set `mine`.
  int setupRows(int I, int k, bool lazy, const Side* mine, int& hard_rows) {
    const HqpLevelView& lv = levels[I];
    const int mi = lv.mi, nq = k + mi;
    DenseQpCore& q = *qp;
    MatMap Cm = q.C.map();
    if (!lazy && !z_identity_) ensureZ();  // the hard rows D_j Z and bound rows Z(v,:)
    const MatMap Dm = lv.D.map(), Zm = Z.map();
    const VecMap xv = vmap(xi, nv);
    q.setDimensions(nq, 0, q.cap_i);
    // Rows: hard rows of higher levels, then bounds (levels with Z != I), then own soft rows.
    int row = 0;
    std::fill_n(in_qp, sum_ineq + nv, static_cast<signed char>(0));
    if (lazy) {
      auto gather = [&](int key) {
        if (mine[key] != Side::Inactive && gatherRow(key, row)) ++row;
      };
      for (int key = 0; key < lv.row_offset; ++key) gather(key);  // the rows of the levels above
      if (!z_identity_) {
        for (int v = 0; v < nv; ++v) gather(sum_ineq + v);
      }
      row = projectHardRows(0, row, k);
    } else {
      for (int j = 0; j < I; ++j) appendHardRowsCompact(levels[j], k, row);
    }
    std::fill_n(q.lb, nq, -kInf);
    std::fill_n(q.ub, nq, kInf);
    if (z_identity_) {
      // Simple bounds on z = xi - xi* (xi* != 0 when the levels above had only inequality
      // rows), widened to contain z = 0 like the hard rows.
      for (int v = 0; v < nv; ++v) {
        q.lb[v] = lb[v] == -kInf ? -kInf : std::fmin(lb[v] - xi[v], 0.0);
        q.ub[v] = ub[v] == kInf ? kInf : std::fmax(ub[v] - xi[v], 0.0);
      }
      if (I == 0) {  // level 0: the bounds themselves (xi* = 0; no widening)
        std::copy_n(lb, nv, q.lb);
        std::copy_n(ub, nv, q.ub);
      }
    } else if (!lazy) {
      for (int v = 0; v < nv; ++v) {
        if (lb[v] == -kInf && ub[v] == kInf) continue;
        Cm.row(row).head(k) = Zm.row(v).head(k);
        keepHardRow(sum_ineq + v, row, k, row);
      }
    }
    hard_rows = row;
    if (mi > 0) {
      if (z_identity_) {
        Cm.block(row, 0, mi, k) = Dm;
      } else {
        Cm.block(row, 0, mi, nv) = Dm;
        projectInPlace(&Cm(row, 0), mi, q.C.stride);
      }
      VecMap dvv = vmap(dv, mi);
      dvv.noalias() = Dm * xv;
      for (int t = 0; t < mi; ++t) {
        q.lo[row + t] = lv.lo[t] - dv[t];
        q.hi[row + t] = lv.hi[t] - dv[t];
        row_id[row + t] = lv.row_offset + t;
      }
      row += mi;
      if (hard_rows > 0) Cm.block(0, k, hard_rows, mi).setZero();
      Cm.block(hard_rows, k, mi, mi).setIdentity();
    }
    q.setDimensions(nq, 0, row);
    return row;
  }
  // The level above that owns hard row `key` (< sum_ineq) of the working sets.
  const HqpLevelView& rowLevel(int key) const {
    int j = 0;
    while (key >= levels[j].row_offset + levels[j].mi) ++j;
    return levels[j];
  }
  // Hard row `key` unprojected into dst (nv entries, stride apart): a row of D_j, or the unit row
  // e_v of a bound row (keys sum_ineq + v).
  void copyHardRow(int key, double* dst, int stride) const {
    Eigen::Map<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> d(dst, nv, Eigen::InnerStride<>(stride));
    if (key < sum_ineq) {
      const HqpLevelView& lv = rowLevel(key);
      d = lv.D.map().row(key - lv.row_offset);
    } else {
      d.setZero();
      d(key - sum_ineq) = 1.0;
    }
  }
  // ||row Z|| of hard row `key` (projected in prow).
  double projectedNorm(int key) {
    copyHardRow(key, prow, 1);
    projectInPlace(prow, 1, 1);
    return vmap(prow, k_).norm();
  }
  // Lazy hard rows: copies hard row `key` unprojected into row `at` of C (row_id[at] = key). False
  // for a bound row without a finite bound (never in a level QP; keepHardRow drops all-zero rows).
  bool gatherRow(int key, int at) {
    if (key >= sum_ineq && lb[key - sum_ineq] == -kInf && ub[key - sum_ineq] == kInf) return false;
    copyHardRow(key, &qp->C.map()(at, 0), qp->C.stride);
    row_id[at] = key;
    return true;
  }
  // Rows [first, end) of C gathered by gatherRow: projected on the null space (D_j Z, Z(v,:)) and
  // kept or dropped by keepHardRow (compacted). Returns the new end.
  int projectHardRows(int first, int end, int k) {
    if (end > first && !z_identity_) projectInPlace(&qp->C.map()(first, 0), end - first, qp->C.stride);
    int row = first;
    for (int src = first; src < end; ++src) keepHardRow(row_id[src], src, k, row);
    return row;
  }
  // violation beyond the active-set QP's stopping rule (QpSettings::feasibility_tol):
  // val < bound with (bound - val) / ||row|| > tol max(1, |bound| / ||row||)
  static bool belowTol(double val, double bound, double nrm, double ftol) {
    return (bound - val) / nrm > ftol * std::fmax(1.0, std::fabs(bound) / nrm);
  }
  // Lazy hard rows (solveLevel): the hard rows of the levels above level I and the bound rows that
  // are not in the level QP, checked at the hot start's step z (k_ entries) by the test the level
  // QP's rows get (hotAttempt): row value D_j (xi* + Z z) - D_j xi* against the interval shifted by
  // the frozen slack and widened to contain 0, scaled by the projected norm ||D_j Z||. Only a row
  // outside its interval is projected (for that norm); rows constant on the null space are not in
  // the level QP and are skipped, as appendHardRowsCompact skips them. Returns the number of
  // violated rows, each appended to the repair's changes (pushChange); -1 on a non-finite value.
  // Leaves xi* + Z z in xnew.
  int lazyViolations(int I, double* z) {
    const VecMap xv = vmap(xi, nv);
    VecMap xn = vmap(xnew, nv);
    xn = xv;
    if (z_identity_) {
      xn += vmap(z, nv);
    } else {
      multiplyZ(z);
      xn += vmap(zy, nv);
    }
    const double ftol = settings->qp.feasibility_tol;
    int count = 0;
    auto check = [&](int key, double val, double lo, double hi, double nrm) {
      if (lo > -kInf && belowTol(val, lo, nrm, ftol)) {
        ++count;
        pushChange({HotChange::Lazy, key, Side::Lower});
      } else if (hi < kInf && belowTol(-val, -hi, nrm, ftol)) {
        ++count;
        pushChange({HotChange::Lazy, key, Side::Upper});
      }
    };
    for (int j = 0; j < I; ++j) {
      const HqpLevelView& lv = levels[j];
      const int mi = lv.mi;
      if (mi == 0) continue;
      const MatMap Dm = lv.D.map();
      VecMap d0 = vmap(dv, mi), d1 = vmap(dnew, mi);
      d0.noalias() = Dm * xv;
      d1.noalias() = Dm * xn;
      for (int t = 0; t < mi; ++t) {
        if (in_qp[lv.row_offset + t]) continue;
        const double shift = lv.slack[t] + d0[t];
        const double lo = std::fmin(lv.lo[t] - shift, 0.0), hi = std::fmax(lv.hi[t] - shift, 0.0);
        const double val = d1[t] - d0[t];
        if (!std::isfinite(val)) return -1;
        if (!(lo - val > 0.0) && !(val - hi > 0.0)) continue;  // inside: no norm needed
        const double full = Dm.row(t).norm();
        const double proj = z_identity_ ? full : projectedNorm(lv.row_offset + t);
        if (!(full > 0.0) || !(proj > settings->zero_row_tol * full)) continue;  // constant row
        check(lv.row_offset + t, val, lo, hi, proj);
      }
    }
    if (!z_identity_) {
      for (int v = 0; v < nv; ++v) {
        if ((lb[v] == -kInf && ub[v] == kInf) || in_qp[sum_ineq + v]) continue;
        const double lo = std::fmin(lb[v] - xi[v], 0.0), hi = std::fmax(ub[v] - xi[v], 0.0);
        const double val = xn[v] - xi[v];
        if (!std::isfinite(val)) return -1;
        if (!(lo - val > 0.0) && !(val - hi > 0.0)) continue;
        const double nrm = projectedNorm(sum_ineq + v);  // ||Z(v,:)||
        if (!(nrm > settings->zero_row_tol)) continue;  // fixed by equalities: not a bound row
        check(sum_ineq + v, val, lo, hi, nrm);
      }
    }
    return count;
  }

  bool solveLevel(int I, bool warm) {
    const HqpLevelView& lv = levels[I];
    HqpLevelResults& res = *lv.res;
    const int me = lv.me, mi = lv.mi;
    const int k = k_;
    level_ = I;
    const MatMap Am = lv.A.map(), Dm = lv.D.map();
    MatMap Bm = B.map();
    VecMap xv = vmap(xi, nv);
    res.num_variables = k;
    res.iterations = 0;
    res.rank = 0;
    bool finite = Am.allFinite() && vmap(lv.b, me).allFinite() && Dm.allFinite();
    for (int t = 0; t < mi && finite; ++t) finite = !std::isnan(lv.lo[t]) && !std::isnan(lv.hi[t]);
    if (!finite) {
      res.status = QpStatus::NonFiniteInput;
      finish(res.status, I);
      return false;
    }
    for (int t = 0; t < mi; ++t) {
      if (lv.lo[t] > lv.hi[t] || lv.lo[t] == kInf || lv.hi[t] == -kInf) {
        res.status = QpStatus::InvalidBounds;
        finish(res.status, I);
        return false;
      }
    }
    // Lazy hard rows: the hot start's level QP holds only the hard rows and bound rows that are
    // active in the previous working set; the others it checks at its solution on xi
    // (lazyViolations) and adds the violated ones, as a repair. Neither the other rows'
    // projections D_j Z, Z(v,:) nor the explicit Z are formed unless the active-set QP needs them.
    Side* mine = levelWs(I);
    lazy_ = warm && settings->hot_start && I > 0;
    if (!lazy_ && !z_identity_ && k + mi > 0) ensureZ();  // the level's rows need it anyway
    // B = A_i Z, c = b_i - A_i xi*  (eq. 11 objective in z), of the rows of A_i that are not all
    // zero (padding rows add a constant to the objective): mb rows
    int mb = 0;
    for (int t = 0; t < me; ++t) {
      if (!(Am.row(t).squaredNorm() > 0.0)) continue;
      Bm.row(mb).head(nv) = Am.row(t);
      c[mb] = lv.b[t] - Am.row(t).dot(xv);
      ++mb;
    }
    if (mb > 0 && !z_identity_) projectInPlace(B.data, mb, B.stride);
    // The null-space update's pivoted QR of B^T, run to completion: factorised before the level
    // solve, it is also the LQ form of the hot start's task when no row of the level is active.
    qr_rank_ = mb > 0 && I + 1 < num_levels && k > 0 ? householderQr(mb, k) : -1;
    const int nq = k + mi;
    if (nq > 0) {
      DenseQpCore& q = *qp;
      MatMap Hm = q.H.map();
      VecMap g = vmap(q.g, nq);
      int hard_rows = 0;
      int row = setupRows(I, k, lazy_, mine, hard_rows);
      QpStatus st = QpStatus::Optimal;
      const bool hot = warm && settings->hot_start && hotSolve(k, mb, hard_rows, row, mine);
      if (!hot && lazy_) row = setupRows(I, k, false, mine, hard_rows);  // every row, for the QP
      if (hot) {
        ++hot_levels_;
        res.iterations = hot_changes_;  // the working-set changes of its repairs
        total_iterations_ += hot_changes_;
      } else {
        // Hessian [B^T B + eps I, 0; 0, I], gradient [-B^T c; 0]
        if (mb > 0) {
          Hm.topLeftCorner(k, k).noalias() = Bm.topLeftCorner(mb, k).transpose() * Bm.topLeftCorner(mb, k);
          g.head(k).noalias() = -Bm.topLeftCorner(mb, k).transpose() * vmap(c, mb);
        } else {
          Hm.topLeftCorner(k, k).setZero();
          g.head(k).setZero();
        }
        Hm.topLeftCorner(k, k).diagonal().array() += settings->regularization;
        if (mi > 0) {
          Hm.block(k, 0, mi, k).setZero();
          Hm.block(0, k, k, mi).setZero();
          Hm.block(k, k, mi, mi).setIdentity();
          g.segment(k, mi).setZero();
        }
        q.setIdentityTail(mi);
        // Cholesky factor of B^T B + eps I from the QR of [B; sqrt(eps) I] (conditioning of B, not
        // of B^T B: rank-deficient tasks are handled by the factorisation, eps only breaks ties).
        q.factorLeastSquares(B, mb, settings->regularization);
        // Iteration budget: per level (qp.max_iterations) and per solve (max_total_iterations).
        const int left = settings->max_total_iterations - total_iterations_;
        qp_settings->max_iterations = std::min(settings->qp.max_iterations, left);
        if (warm) {
          std::fill_n(q.warm_ineq, q.cap_i, Side::Inactive);
          std::fill_n(q.warm_bound, q.cap_n, Side::Inactive);
          for (int r = 0; r < row; ++r) q.warm_ineq[r] = mine[row_id[r]];
          if (z_identity_) {
            for (int v = 0; v < nv; ++v) q.warm_bound[v] = mine[sum_ineq + v];
          }
          st = q.solve(true);
        } else {
          st = q.solve(false);
        }
        storeWorkingSet(mine, row, q.ws_ineq, q.ws_bound);
        res.iterations = q.iterations_;
        total_iterations_ += q.iterations_;
      }
      res.status = st;
      if (st != QpStatus::Optimal) {
        finish(st, I);
        return false;
      }
      // xi* += Z z
      double* zsol = hot ? zhot : q.x;
      if (hot && lazy_) {
        xv = vmap(xnew, nv);  // xi* + Z z of the accepted attempt (lazyViolations)
      } else if (k > 0) {
        if (z_identity_) {
          xv += vmap(zsol, nv);
        } else {
          multiplyZ(zsol);
          xv += vmap(zy, nv);
        }
      }
    } else {
      res.status = QpStatus::Optimal;
    }
    // Slacks at the final point: r = proj_[lo,hi](D xi) - D xi (the QP's r, computed exactly).
    if (mi > 0) {
      VecMap dvv = vmap(dv, mi);
      dvv.noalias() = Dm * xv;
      for (int t = 0; t < mi; ++t) {
        const double v = dv[t];
        lv.slack[t] = std::clamp(v, lv.lo[t], lv.hi[t]) - v;
      }
    }
    // Null space update N_i = N_{i-1} null(A_i N_{i-1}) by pivoted Householder QR of B^T.
    if (me > 0) {
      if (I + 1 < num_levels && k > 0) {
        z_identity_ = false;  // the bounds are rows Z(v,:) from here on (Z = I if the rank is 0)
        const int rank = nullspaceUpdate(std::max(qr_rank_, 0), k);
        res.rank = rank;
        k_ = k - rank;
      }  // the last level's rank is not needed (and not computed: rank stays 0)
    }
    res.nullspace_dim = k_;
    return true;
  }

  // Hot start of one level (HqpSettings::hot_start): the level QP (rows [0, hard_rows) hard,
  // [hard_rows, row) own soft rows with slacks, simple bounds while Z = I) solved with the
  // previous call's working set `mine` as equalities (working_set_lsq.hpp: active hard rows and
  // bounds as constraints, active soft rows' slacks eliminated into the objective), then accepted
  // only if it passes the KKT check of the level QP with the dense QP's scales (docs/qp.md):
  // every row and bound feasible (active ones tight), stationarity on the free variables, and
  // multipliers of the right sign, i.e. active soft rows violated on their side (slack sign),
  // hard rows and bounds with u >= 0. On success z is in zhot and `mine` is kept; otherwise
  // false and the caller runs the active-set QP.
  bool hotSolve(int k, int me, int hard_rows, int row, Side* mine) {
    const DenseQpCore& q = *qp;
    hot_changes_ = 0;
    // The previous call's working set: sides of the rows and (Z = I only) of the simple bounds,
    // each kept only where that side's bound is finite.
    auto finiteSide = [](Side s, double lo, double hi) {
      return (s == Side::Lower && lo > -kInf) || (s == Side::Upper && hi < kInf) ? s : Side::Inactive;
    };
    for (int v = 0; v < k; ++v) fixed_side[v] = finiteSide(z_identity_ ? mine[sum_ineq + v] : Side::Inactive, q.lb[v], q.ub[v]);
    for (int r = 0; r < row; ++r) row_side[r] = finiteSide(mine[row_id[r]], q.lo[r], q.hi[r]);
    // Solve on the working set; a failed check whose defects changes of the working set can repair
    // (drop each row or bound with a negative multiplier, add each violated row or bound on its
    // violated side, all at once: a primal-dual active-set step) is repaired and the level solved
    // again, at most hot_repairs times. The KKT check alone decides what is accepted.
    // Each change is an active-set change: within the level's and the solve's iteration budgets.
    const int budget = std::min(settings->qp.max_iterations, settings->max_total_iterations - total_iterations_);
    for (int attempt = 0;; ++attempt) {
      if (hotAttempt(k, me, hard_rows, row)) break;
      if (nch_ == 0 || attempt >= settings->hot_repairs || hot_changes_ + nch_ > budget) return false;
      // rows and bounds of this attempt's QP first, then the lazy rows' insertions (which move the
      // own soft rows down by one each)
      for (int i = 0; i < nch_; ++i) {
        const HotChange& ch = changes[i];
        if (ch.kind == HotChange::Row) row_side[ch.index] = ch.side;
        if (ch.kind == HotChange::Bound) fixed_side[ch.index] = ch.side;
      }
      for (int i = 0; i < nch_; ++i) {
        const HotChange& ch = changes[i];
        if (ch.kind == HotChange::Lazy && !insertHardRow(ch.index, ch.side, k, hard_rows, row)) return false;
      }
      hot_changes_ += nch_;
    }
    storeWorkingSet(mine, row, row_side, fixed_side);  // accepted: the working set stays
    return true;
  }

  // Lazy hard rows: a violated hard row `key` (not in the level QP) joins it active on `side`, at
  // row hard_rows (the own soft rows move down by one). False if it does not fit.
  bool insertHardRow(int key, Side side, int k, int& hard_rows, int& row) {
    DenseQpCore& q = *qp;
    if (row >= q.cap_i) return false;
    MatMap Cm = q.C.map();
    const int cols = q.n_;
    for (int r = row - 1; r >= hard_rows; --r) {
      Cm.row(r + 1).head(cols) = Cm.row(r).head(cols);
      q.lo[r + 1] = q.lo[r];
      q.hi[r + 1] = q.hi[r];
      row_id[r + 1] = row_id[r];
      row_side[r + 1] = row_side[r];
    }
    if (!gatherRow(key, hard_rows) || projectHardRows(hard_rows, hard_rows + 1, k) != hard_rows + 1) return false;
    Cm.row(hard_rows).segment(k, cols - k).setZero();  // no slack column
    row_side[hard_rows] = side;
    ++hard_rows;
    ++row;
    q.setDimensions(cols, 0, row);
    return true;
  }
  // One working-set solve of hotSolve() and its KKT check: true if accepted; otherwise false, with
  // the repairing changes of the working set in changes[0, nch_) (none: not repairable).
  bool hotAttempt(int k, int me, int hard_rows, int row) {
    nch_ = 0;
    DenseQpCore& q = *qp;
    const MatMap Cm = q.C.map();
    MatMap Mm = Mw.map();
    const double eps = settings->regularization, tol = settings->qp.kkt_tol;
    // Fixed variables (active simple bounds, Z = I only) and free ones.
    int nf = 0;
    for (int v = 0; v < k; ++v) {
      const Side s = fixed_side[v];
      zhot[v] = s == Side::Lower ? q.lb[v] : (s == Side::Upper ? q.ub[v] : 0.0);
      if (s == Side::Inactive) free_idx[nf++] = v;
    }
    // Active hard rows (oriented: n^T z >= e) and the objective rows [B; active soft rows] (B and
    // c already are the top me rows of Mw, mvec).
    int qa = 0, nr = me;
    for (int r = 0; r < row; ++r) {
      const Side s = row_side[r];
      if (s == Side::Inactive) continue;
      if (r < hard_rows) {
        if (qa >= k) return noRepair();  // more active rows than variables: a dependent working set
        act_row[qa] = r;
        act_side[qa] = s;
        ehot[qa] = s == Side::Lower ? q.lo[r] : -q.hi[r];
        ++qa;
      } else {
        if (nr >= lsq->cap_r) return noRepair();
        Mm.row(nr).head(k) = Cm.row(r).head(k);
        mvec[nr] = s == Side::Lower ? q.lo[r] : q.hi[r];
        ++nr;
      }
    }
    auto normal = [&](int a, int j) { return (act_side[a] == Side::Upper ? -1.0 : 1.0) * Cm(act_row[a], j); };
    // The task's LQ form from the null-space update's QR (the solve uses it when P = B: no active
    // row, bound or soft row)
    PivotedLq lq;
    if (qr_rank_ >= 0) lq = {qr, tau, qr_perm, me};
    if (!lsq->solve(Mm, mvec, nr, k, normal, ehot, qa, free_idx, nf, eps, zhot, uhot, lq)) return noRepair();
    // Stationarity: rd = g - N u (g = M^T (M z - m) + eps z), its scale
    // max(1, || |M|^T (|M||z| + |m|) + eps |z| + |N||u| ||_inf), and the bound multipliers.
    const double* g = lsq->gradient();
    double* t = rd + k;  // nr entries: |M||z| + |m|
    VecMap tv = vmap(t, nr);
    tv = vmap(mvec, nr).cwiseAbs();
    for (int j = 0; j < k; ++j) {
      rd[j] = g[j];
      tv += std::fabs(zhot[j]) * Mm.col(j).head(nr).cwiseAbs();
    }
    for (int j = 0; j < k; ++j) ab[j] = eps * std::fabs(zhot[j]) + Mm.col(j).head(nr).cwiseAbs().dot(tv);
    for (int a = 0; a < qa; ++a) {
      const double ua = act_side[a] == Side::Upper ? -uhot[a] : uhot[a];
      const int r = act_row[a];
      for (int j = 0; j < k; ++j) {
        rd[j] -= ua * Cm(r, j);
        ab[j] += std::fabs(ua * Cm(r, j));
      }
    }
    double sc = 1.0;
    for (int j = 0; j < k; ++j) sc = std::fmax(sc, ab[j]);
    // Multiplier signs are required exactly (u >= 0, mu >= 0), not to a tolerance: a slightly
    // wrong-sign multiplier accepted here moves xi along directions that only eps determines
    // (measured on recorded ticks: a tolerance of kkt_tol max(1, |u|) left xi 3e-3 (relative)
    // from the active-set QP's, exact signs 1e-6, which is the distance of either to the
    // reference solver). A negative multiplier, however small, is a defect (dropped by a repair);
    // an exact zero satisfies the conditions.
    // Candidate changes, every one of them (pushChange, counted in nch_): drops (a negative
    // multiplier) and adds (a violated row or bound).
    auto consider = [this](HotChange::Kind kind, int index, Side side) { pushChange({kind, index, side}); };
    for (int j = 0; j < k; ++j) {
      if (fixed_side[j] == Side::Inactive) {
        if (!(std::fabs(rd[j]) <= tol * sc)) return noRepair();  // stationarity: not repairable
      } else {
        const double mu = fixed_side[j] == Side::Lower ? rd[j] : -rd[j];
        if (!(mu >= 0.0)) {                                              // bound multiplier sign
          if (!(mu <= 0.0)) return noRepair();  // NaN
          consider(HotChange::Bound, j, Side::Inactive);
        }
      }
    }
    for (int a = 0; a < qa; ++a) {
      if (!(uhot[a] >= 0.0)) {                                           // row multiplier sign
        if (!(uhot[a] <= 0.0)) return noRepair();
        consider(HotChange::Row, act_row[a], Side::Inactive);
      }
    }
    // Primal: inactive rows and bounds feasible to the active-set QP's own stopping rule
    // (QpSettings::feasibility_tol: violation / ||row|| <= tol max(1, |bound| / ||row||), what
    // the QP would still accept), active hard rows tight to the KKT check's scale
    // kkt_tol max(1, |bound|, ||row||, sum_j |row_j z_j|), active soft rows on their violated side.
    const double ftol = settings->qp.feasibility_tol;
    auto below = [ftol](double val, double bound, double nrm) { return belowTol(val, bound, nrm, ftol); };
    for (int r = 0; r < row; ++r) {
      double val = 0.0, abs_sum = 0.0, nrm2 = 0.0;
      for (int j = 0; j < k; ++j) {
        const double cj = Cm(r, j);
        val += cj * zhot[j];
        abs_sum += std::fabs(cj * zhot[j]);
        nrm2 += cj * cj;
      }
      const double nrm = std::sqrt(nrm2);
      // An all-zero row does not depend on z: hard ones are never in the QP (dropped above), an own
      // one's slack is the same constant whatever z (and is recomputed from xi afterwards).
      if (!(nrm > 0.0)) continue;
      const double lo = q.lo[r], hi = q.hi[r];
      const Side s = row_side[r];
      const bool lo_ok = !(lo > -kInf) || !below(val, lo, nrm);
      const bool hi_ok = !(hi < kInf) || !below(-val, -hi, nrm);
      const double base = tol * std::fmax(1.0, std::fmax(abs_sum, nrm));
      const Side violated = !lo_ok ? Side::Lower : (!hi_ok ? Side::Upper : Side::Inactive);
      if (r < hard_rows) {
        if (violated != Side::Inactive) {
          if (s != Side::Inactive) return noRepair();  // an active row violated: numerical, not repairable
          consider(HotChange::Row, r, violated);
        }
        if (s == Side::Lower && !(std::fabs(val - lo) <= std::fmax(base, tol * std::fabs(lo)))) return noRepair();
        if (s == Side::Upper && !(std::fabs(val - hi) <= std::fmax(base, tol * std::fabs(hi)))) return noRepair();
      } else {
        if (s == Side::Inactive && violated != Side::Inactive) consider(HotChange::Row, r, violated);
        // An active soft row's slack is its multiplier (Lower: u = lo - val, Upper: u = val - hi):
        // its sign is required exactly, like the other multipliers. (With the row kept active, a
        // row that no longer binds sits at val - lo = O(eps) on the wrong side, inside any
        // feasibility tolerance, while the optimum can be O(1) away.)
        if (s == Side::Lower && !(lo - val >= 0.0)) consider(HotChange::Row, r, Side::Inactive);
        if (s == Side::Upper && !(val - hi >= 0.0)) consider(HotChange::Row, r, Side::Inactive);
      }
    }
    if (z_identity_) {
      for (int v = 0; v < k; ++v) {
        if (fixed_side[v] != Side::Inactive) continue;
        if (q.lb[v] > -kInf && below(zhot[v], q.lb[v], 1.0)) consider(HotChange::Bound, v, Side::Lower);
        else if (q.ub[v] < kInf && below(-zhot[v], -q.ub[v], 1.0)) consider(HotChange::Bound, v, Side::Upper);
      }
    }
    // Lazy hard rows (solveLevel): the hard rows not in the level QP, checked on xi; a violated one
    // is an `add` candidate like a violated row of the QP.
    if (lazy_) {
      if (lazyViolations(level_, zhot) < 0) return noRepair();
    }
    if (nch_ > settings->hot_repair_candidates || nch_ > cap_changes) return noRepair();  // the QP's work
    return nch_ == 0;
  }
  // hotAttempt's failure that no change of the working set repairs (none is made)
  bool noRepair() {
    nch_ = 0;
    return false;
  }
  // Appends a candidate change; every one is counted, those beyond the capacity (which holds every
  // row and bound at once) are not stored and make hotAttempt reject the repair.
  void pushChange(const HotChange& ch) {
    if (nch_ < cap_changes) changes[nch_] = ch;
    ++nch_;
  }

  // Householder QR with column pivoting of B^T (k x me) in qr, all min(k, me) steps (column order
  // in qr_perm); returns the numerical rank: the steps before the first pivot column whose norm is
  // below rank_tol times the largest column norm (the later steps do not change those reflectors).
  // The trailing columns' norms are downdated after each step, and recomputed where the downdate
  // has cancelled (LAPACK's xGEQP3 rule, Drmac & Bujanovic 2008), so a pivot near the rank
  // tolerance is always compared with a recomputed norm.
  int householderQr(int me, int k) {
    MatMap Q = qr.map();
    VecMap tv = vmap(tau, me);
    Q.topLeftCorner(k, me) = B.map().topLeftCorner(me, k).transpose();
    double* vn1 = qr_norms;       // partial column norms
    double* vn2 = qr_norms + me;  // norms at the last recomputation
    double maxnorm = 0.0;
    for (int j = 0; j < me; ++j) {
      vn1[j] = vn2[j] = Q.col(j).head(k).norm();
      maxnorm = std::fmax(maxnorm, vn1[j]);
      qr_perm[j] = j;
    }
    const double tol = settings->rank_tol * maxnorm;
    const double tol3z = std::sqrt(std::numeric_limits<double>::epsilon());
    const int steps = std::min(k, me);
    int rank = 0;
    bool full = true;
    for (int j = 0; j < steps; ++j) {
      int p = j;
      for (int cc = j + 1; cc < me; ++cc) {
        if (vn1[cc] > vn1[p]) p = cc;
      }
      if (!(vn1[p] > tol) || maxnorm == 0.0) full = false;
      if (p != j) {
        Q.col(j).head(k).swap(Q.col(p).head(k));
        std::swap(qr_perm[j], qr_perm[p]);
        vn1[p] = vn1[j];
        vn2[p] = vn2[j];
      }
      double beta = 0.0;
      auto col = Q.col(j).segment(j, k - j);
      col.makeHouseholderInPlace(tv(j), beta);
      Q(j, j) = beta;
      if (j + 1 < me && k - j > 1) {
        Q.block(j, j + 1, k - j, me - j - 1).applyHouseholderOnTheLeft(Q.col(j).segment(j + 1, k - j - 1), tv(j), work);
      } else if (j + 1 < me) {
        Q.block(j, j + 1, 1, me - j - 1) *= (1.0 - tv(j));
      }
      for (int cc = j + 1; cc < me; ++cc) {  // the norms of rows j+1..k-1 of the trailing columns
        if (vn1[cc] == 0.0) continue;
        const double ratio = std::fabs(Q(j, cc)) / vn1[cc];
        const double temp = std::fmax(0.0, (1.0 + ratio) * (1.0 - ratio));
        const double scaled = vn1[cc] / vn2[cc];
        if (temp * scaled * scaled <= tol3z) {
          vn1[cc] = vn2[cc] = j + 1 < k ? Q.col(cc).segment(j + 1, k - j - 1).norm() : 0.0;
        } else {
          vn1[cc] *= std::sqrt(temp);
        }
      }
      if (full) ++rank;
    }
    return rank;
  }
  // Z <- Z null(B) from the QR of householderQr (its numerical rank `rank`); returns rank. The
  // new factor of the product form: the trailing k - rank columns of Z H_0 ... H_{rank-1} span N_i.
  int nullspaceUpdate(int rank, int k) {
    if (rank > 0) {
      NullFactor& f = fac[nfac_++];
      f.k = k;
      f.r = rank;
      wyFactors(qr.map(), tau, k, rank, rank, f.V.map(), lsq->wy.T.map(), f.U.map());
    }
    return rank;
  }

};

}  // namespace detail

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
  static constexpr int kHotRows = kMaxEq + kMaxIneq;  ///< objective rows of a hot-start level
  using LevelQp = DenseQp<kQpVars, 0, kQpRows, Dyn>;
  using Levels_t = std::tuple<HqpLevel<NV, Levels::kEq, Levels::kIneq, Dyn>...>;

  Vec<NV, Dyn> lb, ub;  ///< hard variable bounds (default +-inf)
  HqpSettings settings;

  HqpT() {
    detail::allocateFilled(lb, -kInf, NV);
    detail::allocateFilled(ub, kInf, NV);
    detail::allocateFilled(xi_, 0.0, NV);
    detail::allocateFilled(Z_, 0.0, NV, NV);
    detail::allocateFilled(qr_, 0.0, NV, kMaxEq);
    detail::allocateFilled(tau_, 0.0, kMaxEq);
    detail::allocateFilled(work_, 0.0, NV + kMaxEq + 1);
    detail::allocateFilled(dv_, 0.0, kMaxIneq);
    detail::allocateFilled(hot_M_, 0.0, kHotRows, NV);
    detail::allocateFilled(hot_MQ_, 0.0, kHotRows, NV);
    detail::allocateFilled(hot_NT_, 0.0, NV, NV);
    detail::allocateFilled(hot_S_, 0.0, kHotRows + NV, NV);
    detail::allocateFilled(hot_T_, 0.0, NV, kHotRows);
    detail::allocateFilled(hot_vec_, 0.0, kHotVec);
    detail::allocateFilled(wy_V_, 0.0, NV, NV);
    detail::allocateFilled(wy_T_, 0.0, NV, NV);
    detail::allocateFilled(wy_U_, 0.0, NV, NV);
    detail::allocateFilled(wy_W_, 0.0, kWyRows, NV);
    for (int f = 0; f < kNumFactors; ++f) {
      detail::allocateFilled(fac_V_[std::size_t(f)], 0.0, NV, kMaxEq);
      detail::allocateFilled(fac_U_[std::size_t(f)], 0.0, kMaxEq, NV);
      fac_[std::size_t(f)].V = detail::viewOf(fac_V_[std::size_t(f)]);
      fac_[std::size_t(f)].U = detail::viewOf(fac_U_[std::size_t(f)]);
    }
    core_.fac = fac_.data();
    core_.in_qp = in_qp_.data();
    lsq_.wy = {detail::viewOf(wy_V_), detail::viewOf(wy_T_), detail::viewOf(wy_U_), detail::viewOf(wy_W_)};
    {
      double* p = hot_vec_.data();
      auto take = [&p](int n) { double* r = p; p += n; return r; };
      auto& l = lsq_;
      l.cap_v = NV;
      l.cap_r = kHotRows;
      l.MQ = detail::viewOf(hot_MQ_);
      l.NT = detail::viewOf(hot_NT_);
      l.S = detail::viewOf(hot_S_);
      l.T = detail::viewOf(hot_T_);
      l.tau_n = take(NV);
      l.tau_s = take(NV);
      l.tau_t = take(kHotRows);
      l.work = take(2 * (NV + kHotRows) + 1);
      l.rhs = take(kHotRows + NV);
      l.w = take(NV);
      core_.mvec = take(kHotRows);
      core_.zhot = take(NV);
      core_.uhot = take(NV);
      core_.ehot = take(NV);
      core_.rd = take(NV + kHotRows);
      core_.ab = take(NV);
      core_.xnew = take(NV);
      core_.dnew = take(kMaxIneq);
      core_.prow = take(NV);
      core_.zy = take(NV);
      core_.tvec = take(kMaxEq);
      core_.qr_norms = take(2 * kMaxEq);
    }
    core_.lsq = &lsq_;
    core_.Mw = detail::viewOf(hot_M_);
    core_.free_idx = hot_idx_.data();
    core_.act_row = hot_idx_.data() + NV;
    core_.act_side = hot_side_.data();
    core_.row_side = hot_side_.data() + NV;
    core_.fixed_side = hot_side_.data() + NV + kQpRows;  // act_side holds <= NV rows (checked)
    core_.changes = repair_changes_.data();
    core_.cap_changes = static_cast<int>(repair_changes_.size());
    setupViews(std::make_index_sequence<sizeof...(Levels)>{});
    auto& c = core_;
    c.nv = NV;
    c.num_levels = kNumLevels;
    c.sum_ineq = kSumIneq;
    c.lb = lb.data();
    c.ub = ub.data();
    c.xi = xi_.data();
    c.Z = detail::viewOf(Z_);
    c.B = {hot_M_.data(), kMaxEq, NV, kHotRows};  // the top rows of the hot start's M
    c.qr = detail::viewOf(qr_);
    c.c = c.mvec;
    c.tau = tau_.data();
    c.work = work_.data();
    c.dv = dv_.data();
    c.ws = ws_.data();
    c.row_id = row_id_.data();
    c.qr_perm = qr_perm_.data();
    c.levels = views_.data();
    c.qp = &qp_.kernel();
    c.qp_settings = &qp_.settings;
    c.settings = &settings;
    reset();
  }
  HqpT(const HqpT&) = delete;
  HqpT& operator=(const HqpT&) = delete;

  template <int I>
  auto& level() { return std::get<I>(levels_); }
  template <int I>
  const auto& level() const { return std::get<I>(levels_); }

  /// Forget the warm-start working sets.
  void reset() { core_.reset(); }

  /// Solves eq. 11 level by level. warm_start: start each level QP from its previous working set.
  /// Returns Optimal, or the status of the first level that failed (the solution then holds the
  /// result of the levels above it, which is finite).
  QpStatus solve(bool warm_start = true) {
    qp_.settings = settings.qp;
    qp_.settings.hessian_regularization = 0.0;
    return core_.solve(warm_start);
  }

  QpStatus status() const { return core_.status_; }
  int failedLevel() const { return core_.failed_level_; }
  const Vec<NV, Dyn>& solution() const { return xi_; }
  int totalIterations() const { return core_.total_iterations_; }
  /// Levels of the last solve() that the hot start solved (HqpSettings::hot_start).
  int hotLevels() const { return core_.hot_levels_; }
  /// Orthonormal basis of the null space after the last solved level (first nullspaceDim()
  /// columns), formed from the product form on the first call after a solve.
  auto nullspaceBasis() {
    core_.ensureZ();
    return Z_.leftCols(core_.k_);
  }
  int nullspaceDim() const { return core_.k_; }

 private:
  template <std::size_t... Is>
  void setupViews(std::index_sequence<Is...>) {
    constexpr std::array<int, sizeof...(Levels)> sizes{Levels::kIneq...};
    int offset = 0;
    auto one = [&](auto& lv, detail::HqpLevelView& v, std::size_t i) {
      v.A = detail::viewOf(lv.A);
      v.D = detail::viewOf(lv.D);
      v.b = lv.b.data();
      v.lo = lv.lo.data();
      v.hi = lv.hi.data();
      v.slack = lv.slack.data();
      v.me = static_cast<int>(lv.A.rows());
      v.mi = static_cast<int>(lv.D.rows());
      v.row_offset = offset;
      v.res = &lv;
      offset += sizes[i];
    };
    (one(std::get<Is>(levels_), views_[Is], Is), ...);
  }

  Levels_t levels_;
  std::array<detail::HqpLevelView, sizeof...(Levels)> views_{};
  LevelQp qp_;
  std::array<Side, static_cast<std::size_t>(kNumLevels * (kSumIneq + NV))> ws_{};
  std::array<int, static_cast<std::size_t>(kQpRows)> row_id_{};
  std::array<int, static_cast<std::size_t>(kMaxEq)> qr_perm_{};
  Vec<NV, Dyn> xi_;
  Mat<NV, NV, Dyn> Z_;
  Mat<NV, kMaxEq, Dyn> qr_;
  Vec<kMaxEq, Dyn> tau_;
  Vec<NV + kMaxEq + 1, Dyn> work_;
  Vec<kMaxIneq, Dyn> dv_;
  // hot start workspace (working_set_lsq.hpp); kHotVec: the sizes taken from hot_vec_ in the
  // constructor, in its order
  static constexpr int kHotVec = 2 * NV + kHotRows + 2 * (NV + kHotRows) + 1 + (kHotRows + NV) + NV + kHotRows +
                                 3 * NV + (NV + kHotRows) + NV + NV + kMaxIneq + NV + NV + kMaxEq + 2 * kMaxEq;
  Mat<kHotRows, NV, Dyn> hot_M_, hot_MQ_;
  Mat<NV, NV, Dyn> hot_NT_;
  Mat<kHotRows + NV, NV, Dyn> hot_S_;
  Mat<NV, kHotRows, Dyn> hot_T_;
  Vec<kHotVec, Dyn> hot_vec_;
  static constexpr int kWyRows = std::max(NV, kHotRows);
  Mat<NV, NV, Dyn> wy_V_, wy_T_, wy_U_;
  Mat<kWyRows, NV, Dyn> wy_W_;  // compact WY products (working_set_lsq.hpp)
  // product form of Z: one factor per level but the last (HqpCore::NullFactor)
  static constexpr int kNumFactors = std::max(1, kNumLevels - 1);
  std::array<Mat<NV, kMaxEq, Dyn>, static_cast<std::size_t>(kNumFactors)> fac_V_;
  std::array<Mat<kMaxEq, NV, Dyn>, static_cast<std::size_t>(kNumFactors)> fac_U_;
  std::array<detail::HqpCore::NullFactor, static_cast<std::size_t>(kNumFactors)> fac_{};
  std::array<signed char, static_cast<std::size_t>(kSumIneq + NV)> in_qp_{};
  std::array<int, static_cast<std::size_t>(NV + kQpRows)> hot_idx_{};
  std::array<Side, static_cast<std::size_t>(NV + kQpRows + NV)> hot_side_{};
  // a repair's changes: at most every bound, row of the level QP and lazy hard row at once
  std::array<detail::HqpCore::HotChange, static_cast<std::size_t>(NV + kQpRows + kSumIneq + NV)> repair_changes_{};
  detail::WorkingSetLsq lsq_;
  detail::HqpCore core_;
};

/// Fixed-size hierarchical QP (the default; no heap).
template <int NV, class... Levels>
using Hqp = HqpT<NV, false, Levels...>;
/// Same algorithm on Eigen::MatrixXd storage (allocates in the constructor only).
template <int NV, class... Levels>
using HqpDynamic = HqpT<NV, true, Levels...>;

}  // namespace spwbc::qp
