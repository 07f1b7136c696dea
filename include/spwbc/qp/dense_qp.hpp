#pragma once
// Fixed-size dense convex QP, solved by the dual active-set method of Goldfarb & Idnani (1983):
//
//   min_x  1/2 x^T H x + g^T x
//   s.t.   A x  = b                 (NE equality rows)
//          lo <= C x <= hi          (NI two-sided rows; +-inf disables a side)
//          lb <=   x <= ub          (NV simple bounds;  +-inf disables a side)
//
// H must be positive definite (after QpSettings::hessian_regularization). The method keeps
// J = L^{-T} Q^T (H = L L^T) and an upper-triangular R with J^T N_A = [R; 0] for the normals N_A
// of the active set, updated by Givens rotations: O(n^2) per added or dropped constraint.
// It starts at a dual-feasible point (the unconstrained minimum, or the minimum on a given
// working set with non-negative multipliers) and adds the most violated constraint until the
// primal point is feasible. A violated constraint that depends on the active set and admits no
// dual step proves infeasibility only with a Farkas certificate checked on the data
// (QpSettings::infeasibility_tol); without one it is roundoff and is left out until the active set
// changes. At the end the minimiser on the active set is recomputed, refined against the data
// (iterative refinement of the KKT system) and checked: primal feasibility of every row and bound,
// stationarity, multiplier signs (QpSettings::kkt_tol). A failed check re-enters the iteration
// (verify-and-repair pass); Optimal is returned only when the check passes.
//
// Warm start: solve(ws) puts the rows/bounds marked in `ws` into the factorisation, computes the
// minimiser on that set, drops rows with multipliers of the wrong sign one by one, and then runs
// the ordinary iteration. With the optimal working set of a neighbouring problem this needs no
// line-search iterations at all. The solution does not depend on the warm start (H is PD).
// Semidefinite least-squares Hessians: setLeastSquares(M, v, eps) factors M^T M + eps I by a QR of
// [M; sqrt(eps) I] (the conditioning of M, not its square).
//
// Memory: the object *is* the workspace (several NV x NV matrices); make it static or a member,
// never a stack temporary, and do not copy it. solve() performs no heap allocation and throws
// nothing. Sizes are template parameters; setDimensions() may shrink the active leading block
// at run time (used by the hierarchical QP of hqp.hpp).
//
// Compile time: DenseQp<NV, NE, NI> only owns the fixed-size storage; the algorithm is the
// size-independent detail::DenseQpCore, which works on Eigen::Map views of that storage and is
// compiled once per translation unit whatever the number of distinct sizes.
#include <spwbc/qp/status.hpp>
#include <spwbc/qp/storage.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace spwbc::qp {

struct QpSettings {
  /// Budget of active-set changes (added + dropped constraints, warm-start adds and drops, and
  /// repair passes); reaching it gives QpStatus::MaxIterations, so the work of one solve is bounded.
  int max_iterations = 1000;
  double feasibility_tol = 1e-9;    ///< violation / ||row|| must be below tol * max(1, |rhs|/||row||)
  double dependency_tol = 1e-10;    ///< ||d2|| <= tol * ||d||: new normal depends on the active ones
  /// Infeasibility certificate test (Farkas): a violated row p that depends on the active set with
  /// combination coefficients r (n_p = sum_k r_k n_k, r_k <= 0 on active inequalities) proves
  /// infeasibility when rhs_p - sum_k r_k rhs_k > tol * max(1, |rhs_p| + sum_k |r_k rhs_k|) and the
  /// combination residual ||n_p - sum_k r_k n_k||_inf <= certificate_tol * (||n_p|| + sum |r_k| ||n_k||).
  /// Otherwise the row is satisfied up to roundoff and is left out until the active set changes;
  /// the final check below decides.
  double infeasibility_tol = 1e-7;
  double certificate_tol = 1e-8;
  double zero_row_tol = 1e-14;      ///< rows with ||row|| <= tol are treated as all-zero (padding)
  double hessian_regularization = 0.0;  ///< added to diag(H) before the factorisation
  /// Final KKT check (the meaning of QpStatus::Optimal), on the problem data:
  ///  primal: every row/bound violation <= kkt_tol * max(1, |rhs|, ||row||, sum_j |row_j x_j|);
  ///          active rows are tight to the same tolerance (complementarity: inactive multipliers are 0);
  ///  stationarity: ||H x + g - A'y - C'lambda - mu||_inf <= kkt_tol * max(1, || |g| + |H||x| + |N||u| ||_inf);
  ///  dual sign: wrong-sign multipliers <= kkt_tol * max(1, ||u||_inf).
  double kkt_tol = 1e-8;
  int refinement_steps = 3;  ///< iterative-refinement steps of the final KKT solve (per pass)
  int max_passes = 6;        ///< verify-and-repair passes (each re-enters the active-set loop)
};

/// Working set: which side of each inequality row and each bound is active.
template <int NV, int NI>
struct WorkingSet {
  std::array<Side, NI> ineq{};
  std::array<Side, NV> bound{};
  void clear() {
    ineq.fill(Side::Inactive);
    bound.fill(Side::Inactive);
  }
  int size() const {
    int s = 0;
    for (auto v : ineq) s += v != Side::Inactive;
    for (auto v : bound) s += v != Side::Inactive;
    return s;
  }
};

namespace detail {

/// sqrt(a^2 + b^2) for a Givens rotation: the plain formula where no square can overflow or
/// underflow to a wrong result (the larger magnitude in [1e-150, 1e150]; a smaller one that
/// underflows only drops below the rounding of the larger), glibc's overflow-safe hypot
/// otherwise (which costs several times as much: one call per rotation, rows x n per
/// factorisation).
inline double givensNorm(double a, double b) {
  const double m = std::fmax(std::fabs(a), std::fabs(b));
  if (m > 1e-150 && m < 1e150) return std::sqrt(a * a + b * b);
  return std::hypot(a, b);
}

/// The Goldfarb-Idnani algorithm on views of a DenseQp's storage (capacities cap_n/e/i = NV,
/// NE, NI; active sizes n_, ne_, ni_). Not a user type: DenseQp sets the views up once.
class DenseQpCore {
 public:
  int cap_n = 0, cap_e = 0, cap_i = 0;
  MatView H, A, C, L, J, R;
  double *g = nullptr, *b = nullptr, *lo = nullptr, *hi = nullptr, *lb = nullptr, *ub = nullptr;
  double *x = nullptr, *u = nullptr, *d = nullptr, *z = nullptr, *r = nullptr, *w = nullptr, *t = nullptr;
  double *cx = nullptr, *rownorm = nullptr, *y = nullptr, *lambda = nullptr, *mu = nullptr;
  int* act = nullptr;
  Side* side = nullptr;
  double *e = nullptr, *f = nullptr;
  bool *skip = nullptr, *tmp_skip = nullptr, *bound_skip = nullptr, *eq_dep = nullptr;
  Side *ws_ineq = nullptr, *ws_bound = nullptr, *warm_ineq = nullptr, *warm_bound = nullptr;
  const QpSettings* settings = nullptr;

  int n_ = 0, ne_ = 0, ni_ = 0, tail_ = 0;
  int q_ = 0, num_eq_active_ = 0, iterations_ = 0;
  QpStatus status_ = QpStatus::NotSolved;
  /// Set by factorLeastSquares(): L already holds the Cholesky factor of the leading block of H
  /// for the next solve (consumed by it).
  bool factor_given_ = false;
  bool any_tmp_skip_ = false;
  /// Measured by the final check of the last solve (ratios to the kkt_tol scales, see QpSettings).
  double kkt_primal_ = 0.0, kkt_stationarity_ = 0.0, kkt_dual_ = 0.0, act_primal_ = 0.0;
  int passes_ = 0;

  void setDimensions(int n, int ne, int ni) {
    n_ = n < 0 ? 0 : (n > cap_n ? cap_n : n);
    ne_ = ne < 0 ? 0 : (ne > cap_e ? cap_e : ne);
    ni_ = ni < 0 ? 0 : (ni > cap_i ? cap_i : ni);
    if (tail_ > n_) tail_ = n_;
  }
  void setIdentityTail(int m) { tail_ = m < 0 ? 0 : (m > n_ ? n_ : m); }
  void clearWs() {
    std::fill_n(ws_ineq, cap_i, Side::Inactive);
    std::fill_n(ws_bound, cap_n, Side::Inactive);
  }

  /// Cholesky factor of M^T M + eps I (M: rows x m, m = leading non-tail block) from the QR
  /// factorisation of [M; sqrt(eps) I] by Givens row updates (R starts as sqrt(eps) I, each row of
  /// M is rotated in): L = R^T has the conditioning of [M; sqrt(eps) I], not of M^T M + eps I, so
  /// rank-deficient M is handled without squaring its condition number. Stored in L for the next
  /// solve(); H must still hold M^T M + eps I (used by the final KKT check and refinement).
  void factorLeastSquares(const MatView& M, int rows, double eps) {
    const int m = n_ - tail_;
    MatMap Lm = L.map();
    const MatMap Mm = M.map();
    const double se = std::sqrt(std::fmax(eps, 0.0));
    Lm.topLeftCorner(m, m).setZero();
    Lm.topLeftCorner(m, m).diagonal().setConstant(se);
    double* row = e;  // one row of M, rotated into R = L^T
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < m; ++j) row[j] = Mm(i, j);
      for (int j = 0; j < m; ++j) {
        const double bj = row[j];
        if (bj == 0.0) continue;
        const double a = Lm(j, j);
        const double h = givensNorm(a, bj);
        const double c = a / h, sn = bj / h;
        Lm(j, j) = h;
        double* __restrict lc = &Lm(0, j);
        for (int l = j + 1; l < m; ++l) {
          const double t1 = lc[l];
          lc[l] = c * t1 + sn * row[l];
          row[l] = -sn * t1 + c * row[l];
        }
      }
    }
    factor_given_ = true;
  }

  double objective() const {
    const int n = n_;
    const MatMap Hm = H.map();
    double obj = 0.0;
    for (int j = 0; j < n; ++j) {
      double s = 0.5 * Hm(j, j) * x[j];
      for (int i = j + 1; i < n; ++i) s += Hm(i, j) * x[i];
      obj += x[j] * s + g[j] * x[j];
    }
    return obj;
  }

  QpStatus solve(bool warm) { return solveImpl(warm); }

 private:
  int inBase() const { return cap_e; }
  int bdBase() const { return cap_e + cap_i; }

  QpStatus fail(QpStatus s, bool keep_x) {
    status_ = s;
    if (!keep_x || !vmap(x, n_).allFinite()) std::fill_n(x, cap_n, 0.0);
    std::fill_n(y, cap_e, 0.0);
    std::fill_n(lambda, cap_i, 0.0);
    std::fill_n(mu, cap_n, 0.0);
    return s;
  }

  // Oriented normal n and right-hand side of constraint `id` with side `s`: n^T x >= rhs.
  double rhs(int id, Side s) const {
    if (id < inBase()) return b[id];
    if (id < bdBase()) return s == Side::Lower ? lo[id - inBase()] : -hi[id - inBase()];
    return s == Side::Lower ? lb[id - bdBase()] : -ub[id - bdBase()];
  }
  // d = J^T n for constraint id, side s.
  void computeD(int id, Side s) {
    const int n = n_;
    const double sg = s == Side::Upper ? -1.0 : 1.0;
    VecMap dv = vmap(d, n);
    const MatMap Jm = J.map();
    if (id < inBase()) {
      dv.noalias() = Jm.topLeftCorner(n, n).transpose() * A.map().row(id).head(n).transpose();
    } else if (id < bdBase()) {
      dv.noalias() = Jm.topLeftCorner(n, n).transpose() * C.map().row(id - inBase()).head(n).transpose();
      if (sg < 0) dv = -dv;
    } else {
      dv = sg * Jm.row(id - bdBase()).head(n).transpose();
    }
  }
  bool isDependent() const {
    const int n = n_;
    const VecMap dv = vmap(d, n);
    const double d2 = dv.segment(q_, n - q_).norm();
    return !(d2 > settings->dependency_tol * dv.norm());
  }
  // Appends the constraint whose d = J^T n is in d to the factorisation: one Householder
  // reflection P on the trailing n - q columns of J with P d2 = (beta, 0, ..., 0).
  void addToFactorization(int id, Side s) {
    const int n = n_, m = n_ - q_;
    VecMap dv = vmap(d, n);
    if (m > 1) {
      auto d2 = dv.segment(q_, m);
      double tau = 0.0, beta = 0.0;
      d2.makeHouseholderInPlace(tau, beta);
      J.map().block(0, q_, n, m).applyHouseholderOnTheRight(dv.segment(q_ + 1, m - 1), tau, w);
      dv(q_) = beta;
    }
    R.map().col(q_).head(q_ + 1) = dv.head(q_ + 1);
    act[q_] = id;
    side[q_] = s;
    ++q_;
  }
  static void rotateColumns(const MatView& m, int j1, int j2, double c, double s, int rows) {
    double* __restrict p1 = m.data + static_cast<std::ptrdiff_t>(j1) * m.stride;
    double* __restrict p2 = m.data + static_cast<std::ptrdiff_t>(j2) * m.stride;
    for (int i = 0; i < rows; ++i) {
      const double a = p1[i], bb = p2[i];
      p1[i] = c * a + s * bb;
      p2[i] = -s * a + c * bb;
    }
  }
  // Removes active constraint at position l (Givens on R rows and J columns).
  void dropActive(int l) {
    const int n = n_;
    const int id = act[l];
    MatMap Rm = R.map();
    if (id >= inBase()) setWs(id, Side::Inactive);
    clearTmpSkips();  // the active set changes: rows left out for roundoff are reconsidered
    for (int j = l; j < q_ - 1; ++j) {
      Rm.col(j).head(j + 2) = Rm.col(j + 1).head(j + 2);
      act[j] = act[j + 1];
      side[j] = side[j + 1];
      u[j] = u[j + 1];
    }
    --q_;
    for (int j = l; j < q_; ++j) {
      const double a = Rm(j, j), bb = Rm(j + 1, j);
      Rm(j + 1, j) = 0.0;
      if (bb == 0.0) continue;
      const double h = std::sqrt(a * a + bb * bb);
      const double c = a / h, sn = bb / h;
      Rm(j, j) = h;
      for (int col = j + 1; col < q_; ++col) {
        const double r1 = Rm(j, col), r2 = Rm(j + 1, col);
        Rm(j, col) = c * r1 + sn * r2;
        Rm(j + 1, col) = -sn * r1 + c * r2;
      }
      rotateColumns(J, j, j + 1, c, sn, n);
    }
  }
  void clearTmpSkips() {
    if (!any_tmp_skip_) return;
    std::fill_n(tmp_skip, cap_i, false);
    std::fill_n(bound_skip, cap_n, false);
    any_tmp_skip_ = false;
  }
  void setWs(int id, Side s) {
    if (id >= bdBase()) {
      ws_bound[id - bdBase()] = s;
    } else if (id >= inBase()) {
      ws_ineq[id - inBase()] = s;
    }
  }
  // Minimiser on the current active set and its multipliers (see docs/qp.md):
  //   x = J1 R^{-T} b_A - J2 J2^T g,   R u = R^{-T} b_A + J1^T g.
  void computePrimalDual() {
    const int n = n_, q = q_;
    const MatMap Jm = J.map(), Rm = R.map();
    VecMap wv = vmap(w, q), tv = vmap(t, n), xv = vmap(x, n), uv = vmap(u, q);
    for (int k = 0; k < q; ++k) w[k] = rhs(act[k], side[k]);
    if (q > 0) Rm.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(wv);
    tv.noalias() = Jm.topLeftCorner(n, n).transpose() * vmap(g, n);  // J^T g
    xv.noalias() = Jm.leftCols(q).topRows(n) * wv;
    xv.noalias() -= Jm.block(0, q, n, n - q) * tv.segment(q, n - q);
    if (q > 0) {
      uv = wv + tv.head(q);
      Rm.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(uv);
    }
  }
  // Most violated inactive inequality / bound; returns false when the point is feasible.
  bool mostViolated(int& id, Side& sd, double& sval) {
    const int n = n_, ni = ni_;
    const double tol = settings->feasibility_tol;
    double worst = 0.0;
    id = -1;
    if (ni > 0) vmap(cx, ni).noalias() = C.map().topLeftCorner(ni, n) * vmap(x, n);
    auto consider = [&](int cid, double value, double nrm, double l, double h, Side cur) {
      if (cur != Side::Inactive) return;
      if (l > -kInf) {
        const double v = (value - l) / nrm;
        const double th = tol * std::fmax(1.0, std::fabs(l) / nrm);
        if (v < -th && v / th < worst) {
          worst = v / th;
          id = cid;
          sd = Side::Lower;
          sval = value - l;
        }
      }
      if (h < kInf) {
        const double v = (h - value) / nrm;
        const double th = tol * std::fmax(1.0, std::fabs(h) / nrm);
        if (v < -th && v / th < worst) {
          worst = v / th;
          id = cid;
          sd = Side::Upper;
          sval = h - value;
        }
      }
    };
    for (int i = 0; i < ni; ++i) {
      if (skip[i] || tmp_skip[i]) continue;
      consider(inBase() + i, cx[i], rownorm[i], lo[i], hi[i], ws_ineq[i]);
    }
    for (int j = 0; j < n; ++j) {
      if (bound_skip[j]) continue;
      consider(bdBase() + j, x[j], 1.0, lb[j], ub[j], ws_bound[j]);
    }
    return id >= 0;
  }

  QpStatus validate() const {
    const int n = n_, ne = ne_, ni = ni_;
    if (!H.map().topLeftCorner(n, n).allFinite() || !vmap(g, n).allFinite() ||
        !A.map().topLeftCorner(ne, n).allFinite() || !vmap(b, ne).allFinite() ||
        !C.map().topLeftCorner(ni, n).allFinite() || !std::isfinite(settings->hessian_regularization)) {
      return QpStatus::NonFiniteInput;
    }
    auto bad = [](double l, double h) { return std::isnan(l) || std::isnan(h); };
    auto inv = [](double l, double h) { return l > h || l == kInf || h == -kInf; };
    for (int i = 0; i < ni; ++i) {
      if (bad(lo[i], hi[i])) return QpStatus::NonFiniteInput;
      if (inv(lo[i], hi[i])) return QpStatus::InvalidBounds;
    }
    for (int j = 0; j < n; ++j) {
      if (bad(lb[j], ub[j])) return QpStatus::NonFiniteInput;
      if (inv(lb[j], ub[j])) return QpStatus::InvalidBounds;
    }
    return QpStatus::Optimal;
  }

  // H + reg I = L L^T on the leading (n - tail) block, J = L^{-T}; identity on the tail.
  // Eigen's blocked in-place Cholesky and triangular solve on blocks of the workspace.
  bool factorizeHessian(bool given) {
    const int n = n_, m = n_ - tail_;
    const double reg = settings->hessian_regularization;
    MatMap Lfull = L.map(), Jm = J.map();
    auto Lm = Lfull.topLeftCorner(m, m);
    if (given && reg == 0.0) {  // factorLeastSquares(): L holds the factor already
      for (int j = 0; j < m; ++j) {
        if (!(Lm(j, j) > 0.0) || !std::isfinite(Lm(j, j))) return false;
      }
    } else {
      Lm.triangularView<Eigen::Lower>() = H.map().topLeftCorner(m, m);
      Lm.diagonal().array() += reg;
      double maxdiag = 0.0;
      for (int j = 0; j < m; ++j) maxdiag = std::fmax(maxdiag, std::fabs(Lm(j, j)));
      if (m > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(Lm) != -1) return false;
      for (int j = 0; j < m; ++j) {
        if (!(Lm(j, j) * Lm(j, j) > 1e-15 * maxdiag)) return false;
      }
    }
    Jm.topLeftCorner(n, n).setIdentity();
    // L^T J = I by block columns: column block [c0, c1) of the upper-triangular L^{-T} is zero
    // below row c1, so only its leading c1 rows are solved (~n^3/3 instead of n^3 flops).
    constexpr int kBlock = 16;
    for (int c0 = 0; c0 < m; c0 += kBlock) {
      const int c1 = std::min(m, c0 + kBlock);
      auto Jb = Jm.block(0, c0, c1, c1 - c0);
      Lfull.topLeftCorner(c1, c1).triangularView<Eigen::Lower>().transpose().solveInPlace(Jb);
    }
    return true;
  }

  // ---- oriented normals of constraint id (equality row, inequality row or bound), side s
  double normalDot(int id, Side s, const double* v) const {
    const int n = n_;
    const double sg = s == Side::Upper ? -1.0 : 1.0;
    if (id >= bdBase()) return sg * v[id - bdBase()];
    const MatMap M = id < inBase() ? A.map() : C.map();
    const int row = id < inBase() ? id : id - inBase();
    return sg * M.row(row).head(n).dot(vmap(const_cast<double*>(v), n));
  }
  // out += alpha * n(id, s); abs_out += |alpha * n(id, s)| (if given)
  void addNormal(int id, Side s, double alpha, double* out, double* abs_out) const {
    const int n = n_;
    const double a = s == Side::Upper ? -alpha : alpha;
    if (id >= bdBase()) {
      out[id - bdBase()] += a;
      if (abs_out) abs_out[id - bdBase()] += std::fabs(a);
      return;
    }
    const MatMap M = id < inBase() ? A.map() : C.map();
    const int row = id < inBase() ? id : id - inBase();
    for (int j = 0; j < n; ++j) {
      const double v = a * M(row, j);
      out[j] += v;
      if (abs_out) abs_out[j] += std::fabs(v);
    }
  }
  double normalNorm(int id) const {
    if (id >= bdBase()) return 1.0;
    if (id >= inBase()) return rownorm[id - inBase()];
    return A.map().row(id).head(n_).norm();
  }
  // Scale of a primal residual of row `id` at x: max(1, |rhs|, ||row||, sum_j |row_j x_j|).
  double primalScale(int id, double rhs_value) const {
    const int n = n_;
    double s = std::fmax(1.0, std::fabs(rhs_value));
    if (id >= bdBase()) return std::fmax(s, std::fabs(x[id - bdBase()]));
    const MatMap M = id < inBase() ? A.map() : C.map();
    const int row = id < inBase() ? id : id - inBase();
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += std::fabs(M(row, j) * x[j]);
    return std::fmax(s, std::fmax(acc, normalNorm(id)));
  }

  // res = (H + reg I) x + g - N_A u (lower triangle of H); returns the stationarity scale
  // max(1, || |g| + |H||x| + |N_A||u| ||_inf). Uses e for the absolute values.
  double dualResidual(double* res) const {
    const int n = n_, m = n_ - tail_;
    const MatMap Hm = H.map();
    const double reg = settings->hessian_regularization;
    double* ab = e;
    for (int i = 0; i < n; ++i) {
      res[i] = g[i];
      ab[i] = std::fabs(g[i]);
    }
    for (int j = 0; j < n; ++j) {
      const double xj = x[j];
      const double hjj = Hm(j, j) + (j < m ? reg : 0.0);
      res[j] += hjj * xj;
      ab[j] += std::fabs(hjj * xj);
      if (j >= m) continue;  // identity tail: no coupling
      const double* __restrict hc = &Hm(0, j);
      double sj = 0.0, aj = 0.0;
      for (int i = j + 1; i < m; ++i) {
        const double h = hc[i];
        res[i] += h * xj;
        ab[i] += std::fabs(h * xj);
        sj += h * x[i];
        aj += std::fabs(h * x[i]);
      }
      res[j] += sj;
      ab[j] += aj;
    }
    for (int k = 0; k < q_; ++k) addNormal(act[k], side[k], -u[k], res, ab);
    double sc = 1.0;
    for (int i = 0; i < n; ++i) sc = std::fmax(sc, ab[i]);
    return sc;
  }

  // One step of iterative refinement of the KKT system on the active set,
  //   H dx - N du = -rd,  N^T dx = -rp   (rd = H x + g - N u in z, rp = N^T x - rhs in r):
  //   dx = J1 R^{-T}(-rp) - J2 J2^T rd,  du = R^{-1}(R^{-T}(-rp) + J1^T rd)   (same formulas as
  //   computePrimalDual with g := rd, b_A := -rp).
  void refineStep() {
    const int n = n_, q = q_;
    const MatMap Jm = J.map(), Rm = R.map();
    VecMap wv = vmap(w, q), tv = vmap(t, n), dxv = vmap(d, n), rdv = vmap(z, n);
    for (int k = 0; k < q; ++k) w[k] = -r[k];
    if (q > 0) Rm.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(wv);
    tv.noalias() = Jm.topLeftCorner(n, n).transpose() * rdv;
    dxv.noalias() = Jm.leftCols(q).topRows(n) * wv;
    dxv.noalias() -= Jm.block(0, q, n, n - q) * tv.segment(q, n - q);
    vmap(x, n) += dxv;
    if (q > 0) {
      VecMap du = vmap(f, q);
      du = wv + tv.head(q);
      Rm.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(du);
      vmap(u, q) += du;
    }
  }

  // Residuals on the active set: z = dual residual, r = active primal residuals. Returns the
  // worst ratio to the kkt_tol scales (stationarity and active-row tightness).
  double activeResiduals() {
    const double sc = dualResidual(z);
    double worst = vmap(z, n_).lpNorm<Eigen::Infinity>() / sc;
    kkt_stationarity_ = worst;
    act_primal_ = 0.0;
    for (int k = 0; k < q_; ++k) {
      const double rv = rhs(act[k], side[k]);
      r[k] = normalDot(act[k], side[k], x) - rv;
      act_primal_ = std::fmax(act_primal_, std::fabs(r[k]) / primalScale(act[k], rv));
    }
    return std::fmax(worst, act_primal_);
  }

  // Worst violation of inactive rows/bounds (ratio to the kkt_tol scale) and of the dependent
  // (left out) equalities.
  double inactivePrimal(double& eq_worst) const {
    const int n = n_, ni = ni_, ne = ne_;
    double worst = 0.0;
    eq_worst = 0.0;
    const MatMap Am = A.map(), Cm = C.map();
    for (int i = 0; i < ne; ++i) {
      if (!eq_dep[i]) continue;
      const double res = Am.row(i).head(n).dot(vmap(x, n)) - b[i];
      eq_worst = std::fmax(eq_worst, std::fabs(res) / primalScale(i, b[i]));
    }
    for (int i = 0; i < ni; ++i) {
      if (ws_ineq[i] != Side::Inactive) continue;
      const double v = Cm.row(i).head(n).dot(vmap(x, n));
      if (lo[i] > -kInf && v < lo[i]) worst = std::fmax(worst, (lo[i] - v) / primalScale(inBase() + i, lo[i]));
      if (hi[i] < kInf && v > hi[i]) worst = std::fmax(worst, (v - hi[i]) / primalScale(inBase() + i, hi[i]));
    }
    for (int j = 0; j < n; ++j) {
      if (ws_bound[j] != Side::Inactive) continue;
      if (x[j] < lb[j]) worst = std::fmax(worst, (lb[j] - x[j]) / primalScale(bdBase() + j, lb[j]));
      if (x[j] > ub[j]) worst = std::fmax(worst, (x[j] - ub[j]) / primalScale(bdBase() + j, ub[j]));
    }
    return worst;
  }

  // Drops active inequalities with multipliers below -threshold (most negative first) and
  // recomputes the minimiser on the remaining set; false when the iteration budget runs out.
  bool makeDualFeasible(double threshold) {
    for (;;) {
      int worst = -1;
      double wv = -threshold;
      for (int k = num_eq_active_; k < q_; ++k) {
        if (u[k] < wv) {
          wv = u[k];
          worst = k;
        }
      }
      if (worst < 0) return true;
      dropActive(worst);
      if (++iterations_ > settings->max_iterations) return false;
      computePrimalDual();
    }
  }

  // Farkas test for a violated row p (side sp) that depends on the active set with coefficients
  // r = R^{-1} d1 (all <= 0 on active inequalities here): see QpSettings::infeasibility_tol.
  // max(1, |rhs_p| + sum_k |r_k rhs_k|): the scale of the combination of active rows that p
  // depends on (r = R^{-1} d1 in r).
  double dependentScale(int p, Side sp) const {
    double sc = std::fabs(rhs(p, sp));
    for (int k = 0; k < q_; ++k) sc += std::fabs(r[k] * rhs(act[k], side[k]));
    return std::fmax(1.0, sc);
  }
  enum class Dependence { Certificate, Independent, Roundoff };
  Dependence infeasibilityCertificate(int p, Side sp) {
    const int n = n_, q = q_;
    double value = rhs(p, sp), vscale = std::fabs(value);
    double rscale = normalNorm(p);
    double* res = f;
    std::fill_n(res, n, 0.0);
    addNormal(p, sp, 1.0, res, nullptr);
    for (int k = 0; k < q; ++k) {
      const double rk = r[k];
      const double rv = rhs(act[k], side[k]);
      value -= rk * rv;
      vscale += std::fabs(rk * rv);
      rscale += std::fabs(rk) * normalNorm(act[k]);
      addNormal(act[k], side[k], -rk, res, nullptr);
    }
    const double resid = vmap(res, n).lpNorm<Eigen::Infinity>();
    // The dependence test in the metric of J can be wrong for ill-conditioned H: a normal whose
    // combination residual is not small is not dependent in the data.
    if (!(resid <= settings->certificate_tol * rscale)) return Dependence::Independent;
    return value > settings->infeasibility_tol * std::fmax(1.0, vscale) ? Dependence::Certificate
                                                                         : Dependence::Roundoff;
  }

  QpStatus solveImpl(bool warm) {
    iterations_ = 0;
    passes_ = 0;
    q_ = 0;
    kkt_primal_ = kkt_stationarity_ = kkt_dual_ = 0.0;
    clearWs();
    const bool given = factor_given_;
    factor_given_ = false;
    const int n = n_, ne = ne_, ni = ni_;
    const QpSettings& st = *settings;
    if (const QpStatus v = validate(); v != QpStatus::Optimal) return fail(v, false);
    if (!factorizeHessian(given)) return fail(QpStatus::NotConvex, false);
    const MatMap Am = A.map(), Cm = C.map(), Jm = J.map(), Rm = R.map();
    VecMap xv = vmap(x, n), dv = vmap(d, n);

    // Row norms; all-zero rows are never added: feasible ones are ignored, others infeasible
    // (the zero row itself is the certificate).
    const double ztol = st.zero_row_tol;
    for (int i = 0; i < ni; ++i) {
      rownorm[i] = Cm.row(i).head(n).norm();
      const bool zero = !(rownorm[i] > ztol);
      skip[i] = zero || (lo[i] == -kInf && hi[i] == kInf);
      tmp_skip[i] = false;
      if (zero && (lo[i] > st.feasibility_tol * std::fmax(1.0, std::fabs(lo[i])) ||
                   hi[i] < -st.feasibility_tol * std::fmax(1.0, std::fabs(hi[i])))) {
        xv.setZero();
        return fail(QpStatus::Infeasible, true);
      }
    }
    std::fill_n(bound_skip, cap_n, false);
    any_tmp_skip_ = false;
    // Equalities: put them in the factorisation; dependent ones are checked at the end.
    int num_dependent = 0;
    for (int i = 0; i < ne; ++i) {
      eq_dep[i] = false;
      const double eqnorm = Am.row(i).head(n).norm();
      if (!(eqnorm > ztol)) {
        eq_dep[i] = true;
        ++num_dependent;
        continue;
      }
      computeD(i, Side::Lower);
      if (isDependent()) {
        eq_dep[i] = true;
        ++num_dependent;
        continue;
      }
      addToFactorization(i, Side::Lower);
    }
    num_eq_active_ = q_;
    // Warm start: the given working set as equalities.
    if (warm) {
      for (int i = 0; i < ni && q_ < n; ++i) {
        const Side s = warm_ineq[i];
        if (s == Side::Inactive || skip[i]) continue;
        if ((s == Side::Lower && lo[i] == -kInf) || (s == Side::Upper && hi[i] == kInf)) continue;
        computeD(inBase() + i, s);
        if (isDependent()) continue;
        addToFactorization(inBase() + i, s);
        setWs(inBase() + i, s);
        ++iterations_;
      }
      for (int j = 0; j < n && q_ < n; ++j) {
        const Side s = warm_bound[j];
        if (s == Side::Inactive) continue;
        if ((s == Side::Lower && lb[j] == -kInf) || (s == Side::Upper && ub[j] == kInf)) continue;
        computeD(bdBase() + j, s);
        if (isDependent()) continue;
        addToFactorization(bdBase() + j, s);
        setWs(bdBase() + j, s);
        ++iterations_;
      }
    }
    // Make the start dual feasible: drop the most negative inequality multiplier until none.
    computePrimalDual();
    if (!makeDualFeasible(0.0)) return fail(QpStatus::MaxIterations, true);

    for (;;) {  // verify-and-repair passes
      ++passes_;
      // Goldfarb-Idnani main loop.
      for (;;) {
        int p;
        Side sp = Side::Inactive;
        double sval = 0.0;
        if (!mostViolated(p, sp, sval)) break;
        if (!xv.allFinite()) return fail(QpStatus::NumericalError, false);
        double uplus = 0.0;
        for (;;) {
          if (++iterations_ > st.max_iterations) return fail(QpStatus::MaxIterations, true);
          computeD(p, sp);
          const int q = q_;
          VecMap zv = vmap(z, n), rv = vmap(r, q), uv = vmap(u, q);
          zv.noalias() = Jm.block(0, q, n, n - q) * dv.segment(q, n - q);
          if (q > 0) {
            rv = dv.head(q);
            Rm.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(rv);
          }
          // Dual (partial) step limit: first active inequality multiplier to hit zero.
          double t1 = kInf;
          int l = -1;
          for (int k = num_eq_active_; k < q; ++k) {
            if (r[k] > 0.0) {
              const double ratio = std::fmax(u[k], 0.0) / r[k];
              if (ratio < t1) {
                t1 = ratio;
                l = k;
              }
            }
          }
          bool dependent = isDependent();
          const double zn = dv.segment(q, n - q).squaredNorm();  // = z^T n
          // A dependent row violated only at roundoff level (relative to the rows it depends on)
          // is not worth a dual step (r can be tiny, the step huge): same as no dual step.
          const bool roundoff_violation =
              dependent && t1 < kInf &&
              std::fabs(sval) <= std::fmin(settings->infeasibility_tol * dependentScale(p, sp),
                                           0.5 * settings->kkt_tol * primalScale(p, rhs(p, sp)));
          if (dependent && (t1 == kInf || roundoff_violation)) {
            // p depends on the active set and no dual step exists: infeasible only with a
            // Farkas certificate checked on the data; roundoff (no certificate) leaves p out
            // until the active set changes (the final check re-examines every row).
            const Dependence dep = infeasibilityCertificate(p, sp);
            if (dep == Dependence::Certificate) return fail(QpStatus::Infeasible, true);
            if (dep == Dependence::Independent && zn > 0.0) {
              dependent = false;
            } else {
              if (p >= bdBase()) {
                bound_skip[p - bdBase()] = true;
              } else {
                tmp_skip[p - inBase()] = true;
              }
              any_tmp_skip_ = true;
              if (uplus > 0.0) {
                // p already carries the multiplier uplus from dual steps: since n_p = N_A r,
                // move it onto the active set (u += uplus r) so that x stays the minimiser on
                // the active set, and restore dual feasibility if that made a multiplier negative.
                for (int k = 0; k < q; ++k) u[k] += uplus * r[k];
                if (!makeDualFeasible(0.0)) return fail(QpStatus::MaxIterations, true);
              }
              break;
            }
          }
          const double t2 = dependent ? kInf : -sval / zn;  // full (primal) step
          const double tt = std::fmin(t1, t2);
          if (t2 == kInf) {  // only a dual step, then drop the blocking constraint
            uv -= tt * rv;
            uplus += tt;
            dropActive(l);
            continue;
          }
          xv += tt * zv;
          uv -= tt * rv;
          uplus += tt;
          sval += tt * zn;
          if (t2 <= t1) {  // full step: p becomes active
            addToFactorization(p, sp);
            u[q_ - 1] = uplus;
            setWs(p, sp);
            break;
          }
          dropActive(l);  // partial step
        }
      }
      // Clean minimiser on the final active set, refined against the data, then the KKT check.
      computePrimalDual();
      double act_worst = activeResiduals();
      for (int s = 0; s < st.refinement_steps && !(act_worst <= 0.01 * st.kkt_tol); ++s) {
        refineStep();
        act_worst = activeResiduals();
      }
      if (!xv.allFinite() || !vmap(u, q_).allFinite()) return fail(QpStatus::NumericalError, false);
      double eq_worst = 0.0;
      const double in_worst = inactivePrimal(eq_worst);
      double umax = 0.0, uneg = 0.0;
      for (int k = 0; k < q_; ++k) umax = std::fmax(umax, std::fabs(u[k]));
      for (int k = num_eq_active_; k < q_; ++k) uneg = std::fmax(uneg, -u[k]);
      const double dual_worst = uneg / std::fmax(1.0, umax);
      kkt_primal_ = std::fmax(std::fmax(in_worst, eq_worst), act_primal_);
      kkt_dual_ = dual_worst;
      if (eq_worst > 1e3 * st.kkt_tol) {
        // A dependent equality that the accurate solution of the others violates: the equality
        // rows are inconsistent (their dependence is the certificate).
        return fail(QpStatus::Infeasible, true);
      }
      const bool ok = act_worst <= st.kkt_tol && in_worst <= st.kkt_tol && eq_worst <= st.kkt_tol &&
                      dual_worst <= st.kkt_tol;
      if (ok) break;
      if (passes_ >= st.max_passes || act_worst > st.kkt_tol) {
        return fail(act_worst > st.kkt_tol ? QpStatus::NumericalError : QpStatus::MaxIterations, true);
      }
      // Repair: drop wrong-sign multipliers, reconsider every row, and continue the iteration.
      clearTmpSkips();
      if (!makeDualFeasible(0.01 * st.kkt_tol * std::fmax(1.0, umax))) return fail(QpStatus::MaxIterations, true);
    }
    std::fill_n(y, cap_e, 0.0);
    std::fill_n(lambda, cap_i, 0.0);
    std::fill_n(mu, cap_n, 0.0);
    for (int k = 0; k < q_; ++k) {
      const int id = act[k];
      const double sg = side[k] == Side::Upper ? -1.0 : 1.0;
      if (id < inBase()) {
        y[id] = u[k];
      } else if (id < bdBase()) {
        lambda[id - inBase()] = sg * u[k];
      } else {
        mu[id - bdBase()] = sg * u[k];
      }
    }
    status_ = QpStatus::Optimal;
    return status_;
  }
};

}  // namespace detail

template <int NV, int NE, int NI, bool Dyn = false>
class DenseQp {
  static_assert(NV > 0 && NE >= 0 && NI >= 0, "DenseQp: sizes must be non-negative, NV > 0");

 public:
  static constexpr int kNumVariables = NV;
  static constexpr int kNumEqualities = NE;
  static constexpr int kNumInequalities = NI;
  using WorkingSetType = WorkingSet<NV, NI>;

  // ---- problem data, filled in place by the caller (eq. numbers refer to the header comment)
  Mat<NV, NV, Dyn> H;  ///< Hessian (only the leading n x n block is read)
  Vec<NV, Dyn> g;
  Mat<NE, NV, Dyn> A;
  Vec<NE, Dyn> b;
  Mat<NI, NV, Dyn> C;
  Vec<NI, Dyn> lo, hi;
  Vec<NV, Dyn> lb, ub;
  QpSettings settings;

  DenseQp() {
    detail::allocate(H, NV, NV);
    detail::allocate(g, NV);
    detail::allocate(A, NE, NV);
    detail::allocate(b, NE);
    detail::allocate(C, NI, NV);
    detail::allocate(lo, NI);
    detail::allocate(hi, NI);
    detail::allocate(lb, NV);
    detail::allocate(ub, NV);
    detail::allocate(L_, NV, NV);
    detail::allocate(J_, NV, NV);
    detail::allocate(R_, NV, NV);
    detail::allocate(x_, NV);
    detail::allocate(vecs_, NV * kNumVecs);
    detail::allocate(cx_, NI);
    detail::allocate(rownorm_, NI);
    detail::allocate(y_, NE);
    detail::allocate(lambda_, NI);
    detail::allocate(mu_, NV);
    for (auto* m : {&H, &L_, &J_, &R_}) detail::fillValue(*m, 0.0);
    detail::fillValue(g, 0.0);
    detail::fillValue(A, 0.0);
    detail::fillValue(b, 0.0);
    detail::fillValue(C, 0.0);
    detail::fillValue(lo, -kInf);
    detail::fillValue(hi, kInf);
    detail::fillValue(lb, -kInf);
    detail::fillValue(ub, kInf);
    detail::fillValue(x_, 0.0);
    detail::fillValue(vecs_, 0.0);
    detail::fillValue(cx_, 0.0);
    detail::fillValue(rownorm_, 0.0);
    detail::fillValue(y_, 0.0);
    detail::fillValue(lambda_, 0.0);
    detail::fillValue(mu_, 0.0);
    ws_.clear();
    warm_.clear();
    auto& c = core_;
    c.cap_n = NV;
    c.cap_e = NE;
    c.cap_i = NI;
    c.H = detail::viewOf(H);
    c.A = detail::viewOf(A);
    c.C = detail::viewOf(C);
    c.L = detail::viewOf(L_);
    c.J = detail::viewOf(J_);
    c.R = detail::viewOf(R_);
    c.g = g.data();
    c.b = b.data();
    c.lo = lo.data();
    c.hi = hi.data();
    c.lb = lb.data();
    c.ub = ub.data();
    c.x = x_.data();
    double* v = vecs_.data();
    c.u = v;
    c.d = v + NV;
    c.z = v + 2 * NV;
    c.r = v + 3 * NV;
    c.w = v + 4 * NV;
    c.t = v + 5 * NV;
    c.e = v + 6 * NV;
    c.f = v + 7 * NV;
    c.cx = cx_.data();
    c.rownorm = rownorm_.data();
    c.y = y_.data();
    c.lambda = lambda_.data();
    c.mu = mu_.data();
    c.act = act_.data();
    c.side = side_.data();
    c.skip = skip_.data();
    c.tmp_skip = tmp_skip_.data();
    c.bound_skip = bound_skip_.data();
    c.eq_dep = eq_dep_.data();
    c.ws_ineq = ws_.ineq.data();
    c.ws_bound = ws_.bound.data();
    c.warm_ineq = warm_.ineq.data();
    c.warm_bound = warm_.bound.data();
    c.settings = &settings;
    c.setDimensions(NV, NE, NI);
  }
  DenseQp(const DenseQp&) = delete;
  DenseQp& operator=(const DenseQp&) = delete;

  /// Least-squares objective 1/2 ||M x - v||^2  ->  H = M^T M, g = -M^T v (plus any
  /// hessian_regularization at solve time; needed when M has fewer rows or rank than NV).
  template <class DM, class DV>
  void setLeastSquares(const Eigen::MatrixBase<DM>& M, const Eigen::MatrixBase<DV>& v) {
    H.noalias() = M.transpose() * M;
    g.noalias() = -M.transpose() * v;
  }

  /// Least-squares objective 1/2 ||M x - v||^2 + 1/2 eps ||x||^2 with the Cholesky factor taken
  /// from a QR factorisation of [M; sqrt(eps) I] (Givens row updates), so a rank-deficient M is
  /// handled by the factorisation with the conditioning of [M; sqrt(eps) I] instead of
  /// M^T M + eps I. M: a plain column-major matrix with numVariables() columns (call after
  /// setDimensions()); the factor is used by the next solve() only, and only with
  /// settings.hessian_regularization == 0 (otherwise H is refactorised).
  void setLeastSquares(const Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>& M,
                       const Eigen::Ref<const Eigen::VectorXd>& v, double eps) {
    const int n = core_.n_;
    const int rows = static_cast<int>(M.rows());
    auto Hn = H.topLeftCorner(n, n);
    Hn.noalias() = M.leftCols(n).transpose() * M.leftCols(n);
    Hn.diagonal().array() += eps;
    g.head(n).noalias() = -M.leftCols(n).transpose() * v;
    detail::MatView mv{const_cast<double*>(M.data()), rows, n, static_cast<int>(M.outerStride())};
    core_.factorLeastSquares(mv, rows, eps);
  }

  /// Use only the leading n variables, ne equality rows and ni inequality rows (default: all).
  void setDimensions(int n, int ne, int ni) { core_.setDimensions(n, ne, ni); }
  /// Declares that the trailing m active variables have Hessian block I and no coupling to the
  /// others (slack variables of hqp.hpp): their part of the factorisation is skipped.
  void setIdentityTail(int m) { core_.setIdentityTail(m); }
  int numVariables() const { return core_.n_; }

  /// Cold start from the unconstrained minimum.
  QpStatus solve() { return core_.solve(false); }
  /// Warm start from a working set (e.g. workingSet() of a previous, similar problem).
  QpStatus solve(const WorkingSetType& warm) {
    warm_ = warm;  // copy first: `warm` may be workingSet() itself
    return core_.solve(true);
  }

  // ---- results
  QpStatus status() const { return core_.status_; }
  /// Primal solution (leading n entries).
  const Vec<NV, Dyn>& x() const { return x_; }
  /// Multipliers, sign convention  H x + g = A^T y + C^T lambda + mu,  lambda_i >= 0 on an active
  /// lower side, <= 0 on an active upper side, 0 when inactive (same for mu and the bounds).
  const Vec<NE, Dyn>& y() const { return y_; }
  const Vec<NI, Dyn>& lambda() const { return lambda_; }
  const Vec<NV, Dyn>& mu() const { return mu_; }
  /// Active set at the solution; pass it to solve(ws) next time.
  const WorkingSetType& workingSet() const { return ws_; }
  /// Constraints added or dropped (including warm-start adds and drops).
  int iterations() const { return core_.iterations_; }
  int activeSetSize() const { return core_.q_; }
  /// Final KKT check of the last solve, as ratios to the kkt_tol scales of QpSettings (Optimal
  /// implies all three <= kkt_tol).
  double kktPrimal() const { return core_.kkt_primal_; }
  double kktStationarity() const { return core_.kkt_stationarity_; }
  double kktDualSign() const { return core_.kkt_dual_; }
  /// Verify-and-repair passes of the last solve (1 when the first KKT check passed).
  int passes() const { return core_.passes_; }
  double objective() const { return core_.objective(); }

  /// Internal: the size-independent algorithm bound to this object's storage (used by hqp.hpp).
  detail::DenseQpCore& kernel() { return core_; }
  const detail::DenseQpCore& kernel() const { return core_; }

 private:
  static constexpr int kNumVecs = 8;  // u, d, z, r, w, t, e, f
  Mat<NV, NV, Dyn> L_, J_, R_;
  Vec<NV, Dyn> x_;
  Vec<NV * kNumVecs, Dyn> vecs_;
  Vec<NI, Dyn> cx_, rownorm_;
  Vec<NE, Dyn> y_;
  Vec<NI, Dyn> lambda_;
  Vec<NV, Dyn> mu_;
  std::array<int, NV> act_{};
  std::array<Side, NV> side_{};
  std::array<bool, NI> skip_{};
  std::array<bool, NI> tmp_skip_{};
  std::array<bool, NV> bound_skip_{};
  std::array<bool, NE> eq_dep_{};
  WorkingSetType ws_, warm_;
  detail::DenseQpCore core_;
};

}  // namespace spwbc::qp
