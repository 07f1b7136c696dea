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
// primal point is feasible; a violated constraint that cannot be added proves infeasibility.
//
// Warm start: solve(ws) puts the rows/bounds marked in `ws` into the factorisation, computes the
// minimiser on that set, drops rows with multipliers of the wrong sign one by one, and then runs
// the ordinary iteration. With the optimal working set of a neighbouring problem this needs no
// line-search iterations at all. The solution does not depend on the warm start (H is PD).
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
  int max_iterations = 1000;        ///< added + dropped constraints, including warm-start drops
  double feasibility_tol = 1e-9;    ///< violation / ||row|| must be below tol * max(1, |rhs|/||row||)
  double dependency_tol = 1e-10;    ///< ||d2|| <= tol * ||d||: new normal depends on the active ones
  /// A violated row that depends on the active set and cannot be made active proves
  /// infeasibility only if its scaled violation exceeds this; below it the row counts as
  /// satisfied up to roundoff and is ignored for the rest of the solve.
  double infeasibility_tol = 1e-7;
  double zero_row_tol = 1e-14;      ///< rows with ||row|| <= tol are treated as all-zero (padding)
  double hessian_regularization = 0.0;  ///< added to diag(H) before the factorisation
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
  bool *skip = nullptr, *bound_skip = nullptr, *eq_dep = nullptr;
  Side *ws_ineq = nullptr, *ws_bound = nullptr, *warm_ineq = nullptr, *warm_bound = nullptr;
  const QpSettings* settings = nullptr;

  int n_ = 0, ne_ = 0, ni_ = 0, tail_ = 0;
  int q_ = 0, num_eq_active_ = 0, iterations_ = 0;
  QpStatus status_ = QpStatus::NotSolved;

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

  double objective() const {
    const int n = n_;
    const MatMap Hm = H.map();
    double f = 0.0;
    for (int j = 0; j < n; ++j) {
      double s = 0.5 * Hm(j, j) * x[j];
      for (int i = j + 1; i < n; ++i) s += Hm(i, j) * x[i];
      f += x[j] * s + g[j] * x[j];
    }
    return f;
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
      if (skip[i]) continue;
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
  bool factorizeHessian() {
    const int n = n_, m = n_ - tail_;
    const double reg = settings->hessian_regularization;
    MatMap Lfull = L.map(), Jm = J.map();
    auto Lm = Lfull.topLeftCorner(m, m);
    Lm.triangularView<Eigen::Lower>() = H.map().topLeftCorner(m, m);
    Lm.diagonal().array() += reg;
    double maxdiag = 0.0;
    for (int j = 0; j < m; ++j) maxdiag = std::fmax(maxdiag, std::fabs(Lm(j, j)));
    if (m > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(Lm) != -1) return false;
    for (int j = 0; j < m; ++j) {
      if (!(Lm(j, j) * Lm(j, j) > 1e-15 * maxdiag)) return false;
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

  QpStatus solveImpl(bool warm) {
    iterations_ = 0;
    q_ = 0;
    clearWs();
    const int n = n_, ne = ne_, ni = ni_;
    const QpSettings& st = *settings;
    if (const QpStatus v = validate(); v != QpStatus::Optimal) return fail(v, false);
    if (!factorizeHessian()) return fail(QpStatus::NotConvex, false);
    const MatMap Am = A.map(), Cm = C.map(), Jm = J.map(), Rm = R.map();
    VecMap xv = vmap(x, n), dv = vmap(d, n);

    // Row norms; all-zero rows are never added: feasible ones are ignored, others infeasible.
    const double ztol = st.zero_row_tol;
    for (int i = 0; i < ni; ++i) {
      rownorm[i] = Cm.row(i).head(n).norm();
      const bool zero = !(rownorm[i] > ztol);
      skip[i] = zero || (lo[i] == -kInf && hi[i] == kInf);
      if (zero && (lo[i] > st.feasibility_tol * std::fmax(1.0, std::fabs(lo[i])) ||
                   hi[i] < -st.feasibility_tol * std::fmax(1.0, std::fabs(hi[i])))) {
        xv.setZero();
        return fail(QpStatus::Infeasible, true);
      }
    }
    std::fill_n(bound_skip, cap_n, false);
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
    for (;;) {
      computePrimalDual();
      int worst = -1;
      double wv = 0.0;
      for (int k = num_eq_active_; k < q_; ++k) {
        if (u[k] < wv) {
          wv = u[k];
          worst = k;
        }
      }
      if (worst < 0) break;
      dropActive(worst);
      if (++iterations_ > st.max_iterations) return fail(QpStatus::MaxIterations, true);
    }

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
        const bool dependent = isDependent();
        const double zn = dv.segment(q, n - q).squaredNorm();  // = z^T n
        const double t2 = dependent ? kInf : -sval / zn;       // full (primal) step
        const double tt = std::fmin(t1, t2);
        if (tt == kInf) {
          const double nrm = p < bdBase() ? (p < inBase() ? 1.0 : rownorm[p - inBase()]) : 1.0;
          const double r0 = std::fabs(rhs(p, sp));
          if (p >= inBase() && p < bdBase() &&
              std::fabs(sval) / nrm <= st.infeasibility_tol * std::fmax(1.0, r0 / nrm)) {
            skip[p - inBase()] = true;  // satisfied up to roundoff
            break;
          }
          if (p >= bdBase() && std::fabs(sval) <= st.infeasibility_tol * std::fmax(1.0, r0)) {
            bound_skip[p - bdBase()] = true;
            break;
          }
          return fail(QpStatus::Infeasible, true);
        }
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
    // Clean minimiser on the final active set, then check skipped dependent equalities.
    computePrimalDual();
    if (!xv.allFinite()) return fail(QpStatus::NumericalError, false);
    if (num_dependent > 0) {
      for (int i = 0; i < ne; ++i) {
        if (!eq_dep[i]) continue;
        const double res = Am.row(i).head(n).dot(xv) - b[i];
        const double nrm = std::fmax(Am.row(i).head(n).norm(), 1.0);
        if (std::fabs(res) > 1e3 * st.feasibility_tol * std::fmax(nrm, std::fabs(b[i]))) {
          return fail(QpStatus::Infeasible, true);
        }
      }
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
    c.cx = cx_.data();
    c.rownorm = rownorm_.data();
    c.y = y_.data();
    c.lambda = lambda_.data();
    c.mu = mu_.data();
    c.act = act_.data();
    c.side = side_.data();
    c.skip = skip_.data();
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
  double objective() const { return core_.objective(); }

  /// Internal: the size-independent algorithm bound to this object's storage (used by hqp.hpp).
  detail::DenseQpCore& kernel() { return core_; }
  const detail::DenseQpCore& kernel() const { return core_; }

 private:
  static constexpr int kNumVecs = 6;  // u, d, z, r, w, t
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
  std::array<bool, NV> bound_skip_{};
  std::array<bool, NE> eq_dep_{};
  WorkingSetType ws_, warm_;
  detail::DenseQpCore core_;
};

}  // namespace spwbc::qp
