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
  /// Working-set changes the hot start may make at one level before it falls back to the
  /// active-set QP: a failed check that one change repairs (a multiplier of the wrong sign: drop
  /// that row or bound; a violated row or bound: add it) is solved again with the change.
  int hot_repairs = 3;
  /// A failed check is repaired only when it finds at most this many wrong-sign multipliers and
  /// violated rows or bounds together (more usually take more changes than hot_repairs allows,
  /// and the attempts would only add to the fallback's time).
  int hot_repair_candidates = 1;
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
  const HqpLevelView* levels = nullptr;
  DenseQpCore* qp = nullptr;
  QpSettings* qp_settings = nullptr;  ///< the level QP's settings (budget set per level)
  const HqpSettings* settings = nullptr;
  // hot start (working_set_lsq.hpp): objective rows M, m (B, c on top); solution, multipliers, scratch
  WorkingSetLsq* lsq = nullptr;
  MatView Mw;
  double *mvec = nullptr, *zhot = nullptr, *uhot = nullptr, *ehot = nullptr, *rd = nullptr, *ab = nullptr;
  int *free_idx = nullptr, *act_row = nullptr;
  Side *act_side = nullptr, *row_side = nullptr, *fixed_side = nullptr;

  int k_ = 0;
  int hot_levels_ = 0;
  int hot_changes_ = 0;  ///< working-set changes of the last hotSolve()
  bool z_identity_ = true;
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
    for (int i = 0; i < num_levels; ++i) {
      if (!solveLevel(i, warm_start)) break;
    }
    return status_;
  }

 private:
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
    const VecMap xv = vmap(xi, nv);
    VecMap dvv = vmap(dv, mi);
    const int first = row;
    if (z_identity_) {
      Cm.block(first, 0, mi, k) = Dm;
    } else {
      Cm.block(first, 0, mi, k).noalias() = Dm * Zm.leftCols(k);
    }
    dvv.noalias() = Dm * xv;
    for (int t = 0; t < mi; ++t) {
      const double full = Dm.row(t).norm();
      const int src = first + t;
      const double proj = Cm.row(src).head(k).norm();
      if (!(full > 0.0) || !(proj > settings->zero_row_tol * full)) continue;  // constant row
      if (row != src) Cm.row(row).head(k) = Cm.row(src).head(k);
      const double shift = lv.slack[t] + dv[t];
      // z = 0 satisfies the row exactly in exact arithmetic; keep it feasible under roundoff
      // (otherwise a dependent, slightly violated row could be reported as Infeasible).
      qp->lo[row] = std::fmin(lv.lo[t] - shift, 0.0);
      qp->hi[row] = std::fmax(lv.hi[t] - shift, 0.0);
      row_id[row] = lv.row_offset + t;
      ++row;
    }
  }

  bool solveLevel(int I, bool warm) {
    const HqpLevelView& lv = levels[I];
    HqpLevelResults& res = *lv.res;
    const int me = lv.me, mi = lv.mi;
    const int k = k_;
    const MatMap Am = lv.A.map(), Dm = lv.D.map(), Zm = Z.map();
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
    // B = A_i Z, c = b_i - A_i xi*  (eq. 11 objective in z)
    if (me > 0) {
      if (z_identity_) {
        Bm.topRows(me) = Am;
      } else {
        Bm.topLeftCorner(me, k).noalias() = Am * Zm.leftCols(k);
      }
      VecMap cv = vmap(c, me);
      cv = vmap(lv.b, me);
      cv.noalias() -= Am * xv;
    }
    // The null-space update's pivoted QR of B^T, run to completion: factorised before the level
    // solve, it is also the LQ form of the hot start's task when no row of the level is active.
    qr_rank_ = me > 0 && I + 1 < num_levels && k > 0 ? householderQr(me, k) : -1;
    const int nq = k + mi;
    if (nq > 0) {
      DenseQpCore& q = *qp;
      MatMap Hm = q.H.map(), Cm = q.C.map();
      VecMap g = vmap(q.g, nq);
      q.setDimensions(nq, 0, q.cap_i);
      // Rows: hard rows of higher levels, then bounds (levels with Z != I), then own soft rows.
      int row = 0;
      for (int j = 0; j < I; ++j) appendHardRowsCompact(levels[j], k, row);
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
      } else {
        for (int v = 0; v < nv; ++v) {
          if (lb[v] == -kInf && ub[v] == kInf) continue;
          if (!(Zm.row(v).head(k).norm() > settings->zero_row_tol)) continue;  // fixed by equalities
          Cm.row(row).head(k) = Zm.row(v).head(k);
          q.lo[row] = std::fmin(lb[v] - xi[v], 0.0);  // z = 0 stays feasible (see above)
          q.hi[row] = std::fmax(ub[v] - xi[v], 0.0);
          row_id[row] = sum_ineq + v;
          ++row;
        }
      }
      const int hard_rows = row;
      if (mi > 0) {
        if (z_identity_) {
          Cm.block(row, 0, mi, k) = Dm;
        } else {
          Cm.block(row, 0, mi, k).noalias() = Dm * Zm.leftCols(k);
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
      Side* mine = levelWs(I);
      QpStatus st = QpStatus::Optimal;
      const bool hot = warm && settings->hot_start && hotSolve(k, me, hard_rows, row, mine);
      if (hot) {
        ++hot_levels_;
        res.iterations = hot_changes_;  // the working-set changes of its repairs
        total_iterations_ += hot_changes_;
      } else {
        // Hessian [B^T B + eps I, 0; 0, I], gradient [-B^T c; 0]
        if (me > 0) {
          Hm.topLeftCorner(k, k).noalias() = Bm.topLeftCorner(me, k).transpose() * Bm.topLeftCorner(me, k);
          g.head(k).noalias() = -Bm.topLeftCorner(me, k).transpose() * vmap(c, me);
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
        q.factorLeastSquares(B, me, settings->regularization);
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
      if (k > 0) {
        if (z_identity_) {
          xv += vmap(zsol, nv);
        } else {
          xv.noalias() += Zm.leftCols(k) * vmap(zsol, k);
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
        const bool was_identity = z_identity_;
        z_identity_ = false;  // Z is written by nullspaceUpdate (from the identity when it was one)
        const int rank = nullspaceUpdate(qr_rank_, k, was_identity);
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
    // Solve on the working set; a failed check that one change of the working set can repair
    // (drop the row or bound with the most negative multiplier, else add the most violated row or
    // bound on its violated side) is repaired and the level solved again, at most hot_repairs
    // times. The KKT check alone decides what is accepted.
    // Each repair is an active-set change: within the level's and the solve's iteration budgets.
    const int repairs = std::min({settings->hot_repairs, settings->qp.max_iterations,
                                  settings->max_total_iterations - total_iterations_});
    for (int attempt = 0;; ++attempt) {
      HotChange ch;
      if (hotAttempt(k, me, hard_rows, row, ch)) break;
      if (ch.kind == HotChange::None || attempt >= repairs) return false;
      if (ch.kind == HotChange::Row) row_side[ch.index] = ch.side;
      else fixed_side[ch.index] = ch.side;
      hot_changes_ = attempt + 1;
    }
    storeWorkingSet(mine, row, row_side, fixed_side);  // accepted: the working set stays
    return true;
  }

  // One working-set solve of hotSolve() and its KKT check: true if accepted; otherwise false, with
  // the repairing change of the working set in ch (kind None: not repairable).
  struct HotChange {
    enum Kind { None, Row, Bound } kind = None;
    int index = -1;
    Side side = Side::Inactive;
    double score = 0.0;  ///< negative multiplier / scaled violation of the candidate
  };
  bool hotAttempt(int k, int me, int hard_rows, int row, HotChange& ch) {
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
        if (qa >= k) return false;  // more active rows than variables: a dependent working set
        act_row[qa] = r;
        act_side[qa] = s;
        ehot[qa] = s == Side::Lower ? q.lo[r] : -q.hi[r];
        ++qa;
      } else {
        if (nr >= lsq->cap_r) return false;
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
    if (!lsq->solve(Mm, mvec, nr, k, normal, ehot, qa, free_idx, nf, eps, zhot, uhot, lq)) return false;
    // Stationarity: rd = g - N u (g = M^T (M z - m) + eps z), its scale
    // max(1, || |M|^T (|M||z| + |m|) + eps |z| + |N||u| ||_inf), and the bound multipliers.
    const double* g = lsq->gradient();
    double* t = rd + k;  // nr entries: |M||z| + |m|
    for (int i = 0; i < nr; ++i) t[i] = std::fabs(mvec[i]);
    for (int j = 0; j < k; ++j) {
      rd[j] = g[j];
      const double zj = std::fabs(zhot[j]);
      for (int i = 0; i < nr; ++i) t[i] += std::fabs(Mm(i, j)) * zj;
    }
    for (int j = 0; j < k; ++j) {
      double acc = eps * std::fabs(zhot[j]);
      for (int i = 0; i < nr; ++i) acc += std::fabs(Mm(i, j)) * t[i];
      ab[j] = acc;
    }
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
    // Candidate changes: `drop` (the most negative multiplier), `add` (the most violated row or
    // bound, violation / ||row||).
    HotChange drop, add;
    int candidates = 0;
    auto consider = [&candidates](HotChange& best, HotChange::Kind kind, int index, Side side, double score) {
      ++candidates;
      if (best.kind == HotChange::None || score > best.score) best = {kind, index, side, score};
    };
    for (int j = 0; j < k; ++j) {
      if (fixed_side[j] == Side::Inactive) {
        if (!(std::fabs(rd[j]) <= tol * sc)) return false;              // stationarity: not repairable
      } else {
        const double mu = fixed_side[j] == Side::Lower ? rd[j] : -rd[j];
        if (!(mu >= 0.0)) {                                              // bound multiplier sign
          if (!(mu <= 0.0)) return false;                                // NaN
          consider(drop, HotChange::Bound, j, Side::Inactive, -mu);
        }
      }
    }
    for (int a = 0; a < qa; ++a) {
      if (!(uhot[a] >= 0.0)) {                                           // row multiplier sign
        if (!(uhot[a] <= 0.0)) return false;
        consider(drop, HotChange::Row, act_row[a], Side::Inactive, -uhot[a]);
      }
    }
    // Primal: inactive rows and bounds feasible to the active-set QP's own stopping rule
    // (QpSettings::feasibility_tol: violation / ||row|| <= tol max(1, |bound| / ||row||), what
    // the QP would still accept), active hard rows tight to the KKT check's scale
    // kkt_tol max(1, |bound|, ||row||, sum_j |row_j z_j|), active soft rows on their violated side.
    const double ftol = settings->qp.feasibility_tol;
    auto below = [&](double val, double bound, double nrm) {  // val < bound beyond the QP's tolerance
      return (bound - val) / nrm > ftol * std::fmax(1.0, std::fabs(bound) / nrm);
    };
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
      const double violation = violated == Side::Lower ? (lo - val) / nrm : (val - hi) / nrm;
      if (r < hard_rows) {
        if (violated != Side::Inactive) {
          if (s != Side::Inactive) return false;  // an active row violated: numerical, not repairable
          consider(add, HotChange::Row, r, violated, violation);
        }
        if (s == Side::Lower && !(std::fabs(val - lo) <= std::fmax(base, tol * std::fabs(lo)))) return false;
        if (s == Side::Upper && !(std::fabs(val - hi) <= std::fmax(base, tol * std::fabs(hi)))) return false;
      } else {
        if (s == Side::Inactive && violated != Side::Inactive) consider(add, HotChange::Row, r, violated, violation);
        // An active soft row's slack is its multiplier (Lower: u = lo - val, Upper: u = val - hi):
        // its sign is required exactly, like the other multipliers. (With the row kept active, a
        // row that no longer binds sits at val - lo = O(eps) on the wrong side, inside any
        // feasibility tolerance, while the optimum can be O(1) away.)
        if (s == Side::Lower && !(lo - val >= 0.0)) consider(drop, HotChange::Row, r, Side::Inactive, val - lo);
        if (s == Side::Upper && !(val - hi >= 0.0)) consider(drop, HotChange::Row, r, Side::Inactive, hi - val);
      }
    }
    if (z_identity_) {
      for (int v = 0; v < k; ++v) {
        if (fixed_side[v] != Side::Inactive) continue;
        if (q.lb[v] > -kInf && below(zhot[v], q.lb[v], 1.0)) consider(add, HotChange::Bound, v, Side::Lower, q.lb[v] - zhot[v]);
        else if (q.ub[v] < kInf && below(-zhot[v], -q.ub[v], 1.0)) consider(add, HotChange::Bound, v, Side::Upper, zhot[v] - q.ub[v]);
      }
    }
    ch = drop.kind != HotChange::None ? drop : add;
    if (candidates > settings->hot_repair_candidates) {  // more than one change away: the QP's work
      ch = HotChange{};
      return false;
    }
    return ch.kind == HotChange::None;
  }

  // Householder QR with column pivoting of B^T (k x me) in qr, all min(k, me) steps (column order
  // in qr_perm); returns the numerical rank: the steps before the first pivot column whose norm is
  // below rank_tol times the largest column norm (the later steps do not change those reflectors).
  int householderQr(int me, int k) {
    MatMap Q = qr.map();
    VecMap tv = vmap(tau, me);
    Q.topLeftCorner(k, me) = B.map().topLeftCorner(me, k).transpose();
    double maxnorm = 0.0;
    for (int j = 0; j < me; ++j) {
      maxnorm = std::fmax(maxnorm, Q.col(j).head(k).norm());
      qr_perm[j] = j;
    }
    const double tol = settings->rank_tol * maxnorm;
    const int steps = std::min(k, me);
    int rank = 0;
    bool full = true;
    for (int j = 0; j < steps; ++j) {
      int p = j;
      double best = -1.0;
      for (int cc = j; cc < me; ++cc) {
        const double nrm = Q.col(cc).segment(j, k - j).squaredNorm();
        if (nrm > best) {
          best = nrm;
          p = cc;
        }
      }
      if (!(std::sqrt(best) > tol) || maxnorm == 0.0) full = false;
      if (p != j) {
        Q.col(j).head(k).swap(Q.col(p).head(k));
        std::swap(qr_perm[j], qr_perm[p]);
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
      if (full) ++rank;
    }
    return rank;
  }
  // Z <- Z null(B) from the QR of householderQr (its numerical rank `rank`); returns rank.
  int nullspaceUpdate(int rank, int k, bool z_was_identity) {
    MatMap Zm = Z.map();
    const MatMap Q = qr.map();
    // Z <- (Z H_0 H_1 ... H_{rank-1})(:, rank:k) (compact WY): the trailing k - rank columns of
    // Z Q span N_i; only they are formed, into the leading columns.
    applyReflectorsRight(Zm, nv, k, Q, tau, rank, lsq->wy, rank, true, z_was_identity);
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
    }
    core_.lsq = &lsq_;
    core_.Mw = detail::viewOf(hot_M_);
    core_.free_idx = hot_idx_.data();
    core_.act_row = hot_idx_.data() + NV;
    core_.act_side = hot_side_.data();
    core_.row_side = hot_side_.data() + NV;
    core_.fixed_side = hot_side_.data() + NV + kQpRows;  // act_side holds <= NV rows (checked)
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
  /// Orthonormal basis of the null space after the last solved level (first nullspaceDim() columns).
  auto nullspaceBasis() const { return Z_.leftCols(core_.k_); }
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
                                 3 * NV + (NV + kHotRows) + NV;
  Mat<kHotRows, NV, Dyn> hot_M_, hot_MQ_;
  Mat<NV, NV, Dyn> hot_NT_;
  Mat<kHotRows + NV, NV, Dyn> hot_S_;
  Mat<NV, kHotRows, Dyn> hot_T_;
  Vec<kHotVec, Dyn> hot_vec_;
  static constexpr int kWyRows = std::max(NV, kHotRows);
  Mat<NV, NV, Dyn> wy_V_, wy_T_, wy_U_;
  Mat<kWyRows, NV, Dyn> wy_W_;  // compact WY products (working_set_lsq.hpp)
  std::array<int, static_cast<std::size_t>(NV + kQpRows)> hot_idx_{};
  std::array<Side, static_cast<std::size_t>(NV + kQpRows + NV)> hot_side_{};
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
