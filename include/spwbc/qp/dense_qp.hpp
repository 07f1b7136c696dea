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
#include <spwbc/qp/status.hpp>
#include <spwbc/qp/storage.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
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
    detail::allocate(u_, NV);
    detail::allocate(d_, NV);
    detail::allocate(z_, NV);
    detail::allocate(r_, NV);
    detail::allocate(w_, NV);
    detail::allocate(t_, NV);
    detail::allocate(cx_, NI);
    detail::allocate(rownorm_, NI);
    detail::allocate(y_, NE);
    detail::allocate(lambda_, NI);
    detail::allocate(mu_, NV);
    H.setZero();
    g.setZero();
    A.setZero();
    b.setZero();
    C.setZero();
    lo.setConstant(-kInf);
    hi.setConstant(kInf);
    lb.setConstant(-kInf);
    ub.setConstant(kInf);
    L_.setZero();
    J_.setZero();
    R_.setZero();
    x_.setZero();
    u_.setZero();
    d_.setZero();
    z_.setZero();
    r_.setZero();
    w_.setZero();
    t_.setZero();
    cx_.setZero();
    rownorm_.setZero();
    y_.setZero();
    lambda_.setZero();
    mu_.setZero();
    ws_.clear();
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
  void setDimensions(int n, int ne, int ni) {
    n_ = n < 0 ? 0 : (n > NV ? NV : n);
    ne_ = ne < 0 ? 0 : (ne > NE ? NE : ne);
    ni_ = ni < 0 ? 0 : (ni > NI ? NI : ni);
    if (tail_ > n_) tail_ = n_;
  }
  /// Declares that the trailing m active variables have Hessian block I and no coupling to the
  /// others (slack variables of hqp.hpp): their part of the factorisation is skipped.
  void setIdentityTail(int m) { tail_ = m < 0 ? 0 : (m > n_ ? n_ : m); }
  int numVariables() const { return n_; }

  /// Cold start from the unconstrained minimum.
  QpStatus solve() { return solveImpl(nullptr); }
  /// Warm start from a working set (e.g. workingSet() of a previous, similar problem).
  QpStatus solve(const WorkingSetType& warm) {
    warm_ = warm;  // copy first: `warm` may be workingSet() itself
    return solveImpl(&warm_);
  }

  // ---- results
  QpStatus status() const { return status_; }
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
  int iterations() const { return iterations_; }
  int activeSetSize() const { return q_; }
  double objective() const {
    const auto n = n_;
    return 0.5 * x_.head(n).dot(H.topLeftCorner(n, n).template selfadjointView<Eigen::Lower>() * x_.head(n)) +
           g.head(n).dot(x_.head(n));
  }

 private:
  // Constraint ids: [0, NE) equalities, [NE, NE+NI) rows of C, [NE+NI, NE+NI+NV) bounds.
  static constexpr int kEqBase = 0;
  static constexpr int kInBase = NE;
  static constexpr int kBdBase = NE + NI;

  QpStatus fail(QpStatus s, bool keep_x) {
    status_ = s;
    if (!keep_x || !x_.head(n_).allFinite()) x_.setZero();
    y_.setZero();
    lambda_.setZero();
    mu_.setZero();
    return s;
  }

  // Oriented normal n and right-hand side of constraint `id` with side `s`: n^T x >= rhs.
  double rhs(int id, Side s) const {
    if constexpr (NE > 0) {
      if (id < kInBase) return b(id);
    }
    if constexpr (NI > 0) {
      if (id < kBdBase) return s == Side::Lower ? lo(id - kInBase) : -hi(id - kInBase);
    }
    return s == Side::Lower ? lb(id - kBdBase) : -ub(id - kBdBase);
  }
  // d = J^T n for constraint id, side s.
  void computeD(int id, Side s) {
    const int n = n_;
    const double sg = s == Side::Upper ? -1.0 : 1.0;
    if (id < kInBase) {
      if constexpr (NE > 0) d_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * A.row(id).head(n).transpose();
    } else if (id < kBdBase) {
      if constexpr (NI > 0) {
        d_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * C.row(id - kInBase).head(n).transpose();
        if (sg < 0) d_.head(n) = -d_.head(n);
      }
    } else {
      d_.head(n) = sg * J_.row(id - kBdBase).head(n).transpose();
    }
  }
  bool isDependent() const {
    const int n = n_;
    const double d2 = d_.segment(q_, n - q_).norm();
    return !(d2 > settings.dependency_tol * d_.head(n).norm());
  }
  // Appends the constraint whose d = J^T n is in d_ to the factorisation: one Householder
  // reflection P on the trailing n - q columns of J with P d2 = (beta, 0, ..., 0).
  void addToFactorization(int id, Side s) {
    const int n = n_, m = n_ - q_;
    if (m > 1) {
      auto d2 = d_.segment(q_, m);
      double tau = 0.0, beta = 0.0;
      d2.makeHouseholderInPlace(tau, beta);
      J_.block(0, q_, n, m).applyHouseholderOnTheRight(d_.segment(q_ + 1, m - 1), tau, w_.data());
      d_(q_) = beta;
    }
    R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
    act_[q_] = id;
    side_[q_] = s;
    ++q_;
  }
  template <class M>
  static void rotateColumns(M& m, int j1, int j2, double c, double s, int rows) {
    double* __restrict p1 = m.col(j1).data();
    double* __restrict p2 = m.col(j2).data();
    for (int i = 0; i < rows; ++i) {
      const double a = p1[i], bb = p2[i];
      p1[i] = c * a + s * bb;
      p2[i] = -s * a + c * bb;
    }
  }
  // Removes active constraint at position l (Givens on R rows and J columns).
  void dropActive(int l) {
    const int n = n_;
    const int id = act_[l];
    if (id >= kInBase) setWs(id, Side::Inactive);
    for (int j = l; j < q_ - 1; ++j) {
      R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
      act_[j] = act_[j + 1];
      side_[j] = side_[j + 1];
      u_(j) = u_(j + 1);
    }
    --q_;
    for (int j = l; j < q_; ++j) {
      const double a = R_(j, j), bb = R_(j + 1, j);
      R_(j + 1, j) = 0.0;
      if (bb == 0.0) continue;
      const double h = std::sqrt(a * a + bb * bb);
      const double c = a / h, sn = bb / h;
      R_(j, j) = h;
      for (int col = j + 1; col < q_; ++col) {
        const double r1 = R_(j, col), r2 = R_(j + 1, col);
        R_(j, col) = c * r1 + sn * r2;
        R_(j + 1, col) = -sn * r1 + c * r2;
      }
      rotateColumns(J_, j, j + 1, c, sn, n);
    }
  }
  void setWs(int id, Side s) {
    if (id >= kBdBase) {
      ws_.bound[static_cast<std::size_t>(id - kBdBase)] = s;
    } else if (id >= kInBase) {
      ws_.ineq[static_cast<std::size_t>(id - kInBase)] = s;
    }
  }
  // Minimiser on the current active set and its multipliers (see docs/qp.md):
  //   x = J1 R^{-T} b_A - J2 J2^T g,   R u = R^{-T} b_A + J1^T g.
  void computePrimalDual() {
    const int n = n_, q = q_;
    for (int k = 0; k < q; ++k) w_(k) = rhs(act_[k], side_[k]);
    if (q > 0) {
      R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().transpose().solveInPlace(w_.head(q));
    }
    t_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * g.head(n);  // J^T g
    x_.head(n).noalias() = J_.leftCols(q).topRows(n) * w_.head(q);
    x_.head(n).noalias() -= J_.block(0, q, n, n - q) * t_.segment(q, n - q);
    if (q > 0) {
      u_.head(q) = w_.head(q) + t_.head(q);
      R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(u_.head(q));
    }
  }
  // Most violated inactive inequality / bound; returns false when the point is feasible.
  bool mostViolated(int& id, Side& side, double& sval) {
    const int n = n_, ni = ni_;
    const double tol = settings.feasibility_tol;
    double worst = 0.0;
    id = -1;
    if (ni > 0) cx_.head(ni).noalias() = C.topLeftCorner(ni, n) * x_.head(n);
    auto consider = [&](int cid, double value, double nrm, double l, double h, Side cur) {
      if (cur != Side::Inactive) return;
      if (l > -kInf) {
        const double v = (value - l) / nrm;
        const double th = tol * std::fmax(1.0, std::fabs(l) / nrm);
        if (v < -th && v / th < worst) {
          worst = v / th;
          id = cid;
          side = Side::Lower;
          sval = value - l;
        }
      }
      if (h < kInf) {
        const double v = (h - value) / nrm;
        const double th = tol * std::fmax(1.0, std::fabs(h) / nrm);
        if (v < -th && v / th < worst) {
          worst = v / th;
          id = cid;
          side = Side::Upper;
          sval = h - value;
        }
      }
    };
    for (int i = 0; i < ni; ++i) {
      if (skip_[static_cast<std::size_t>(i)]) continue;
      consider(kInBase + i, cx_(i), rownorm_(i), lo(i), hi(i), ws_.ineq[static_cast<std::size_t>(i)]);
    }
    for (int j = 0; j < n; ++j) {
      if (bound_skip_[static_cast<std::size_t>(j)]) continue;
      consider(kBdBase + j, x_(j), 1.0, lb(j), ub(j), ws_.bound[static_cast<std::size_t>(j)]);
    }
    return id >= 0;
  }

  QpStatus validate() {
    const int n = n_, ne = ne_, ni = ni_;
    if (!H.topLeftCorner(n, n).allFinite() || !g.head(n).allFinite() || !A.topLeftCorner(ne, n).allFinite() ||
        !b.head(ne).allFinite() || !C.topLeftCorner(ni, n).allFinite() || !std::isfinite(settings.hessian_regularization)) {
      return QpStatus::NonFiniteInput;
    }
    auto bad = [](double l, double h) { return std::isnan(l) || std::isnan(h); };
    auto inv = [](double l, double h) { return l > h || l == kInf || h == -kInf; };
    for (int i = 0; i < ni; ++i) {
      if (bad(lo(i), hi(i))) return QpStatus::NonFiniteInput;
      if (inv(lo(i), hi(i))) return QpStatus::InvalidBounds;
    }
    for (int j = 0; j < n; ++j) {
      if (bad(lb(j), ub(j))) return QpStatus::NonFiniteInput;
      if (inv(lb(j), ub(j))) return QpStatus::InvalidBounds;
    }
    return QpStatus::Optimal;
  }

  // H + reg I = L L^T on the leading (n - tail) block, J = L^{-T}; identity on the tail.
  // Eigen's blocked in-place Cholesky and triangular solve on blocks of the workspace.
  bool factorizeHessian() {
    const int n = n_, m = n_ - tail_;
    const double reg = settings.hessian_regularization;
    auto Lm = L_.topLeftCorner(m, m);
    Lm.template triangularView<Eigen::Lower>() = H.topLeftCorner(m, m);
    Lm.diagonal().array() += reg;
    double maxdiag = 0.0;
    for (int j = 0; j < m; ++j) maxdiag = std::fmax(maxdiag, std::fabs(Lm(j, j)));
    if (m > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(Lm) != -1) return false;
    for (int j = 0; j < m; ++j) {
      if (!(Lm(j, j) * Lm(j, j) > 1e-15 * maxdiag)) return false;
    }
    auto Jn = J_.topLeftCorner(n, n);
    Jn.setIdentity();
    if (m > 0) {
      Lm.template triangularView<Eigen::Lower>().transpose().solveInPlace(J_.topLeftCorner(m, m));
    }
    return true;
  }

  QpStatus solveImpl(const WorkingSetType* warm) {
    iterations_ = 0;
    q_ = 0;
    ws_.clear();
    const int n = n_, ne = ne_, ni = ni_;
    if (const QpStatus v = validate(); v != QpStatus::Optimal) return fail(v, false);
    if (!factorizeHessian()) return fail(QpStatus::NotConvex, false);

    // Row norms; all-zero rows are never added: feasible ones are ignored, others infeasible.
    const double ztol = settings.zero_row_tol;
    for (int i = 0; i < ni; ++i) {
      if constexpr (NI > 0) rownorm_(i) = C.row(i).head(n).norm();
      const bool zero = !(rownorm_(i) > ztol);
      skip_[static_cast<std::size_t>(i)] = zero || (lo(i) == -kInf && hi(i) == kInf);
      if (zero && (lo(i) > settings.feasibility_tol * std::fmax(1.0, std::fabs(lo(i))) ||
                   hi(i) < -settings.feasibility_tol * std::fmax(1.0, std::fabs(hi(i))))) {
        x_.head(n).setZero();
        return fail(QpStatus::Infeasible, true);
      }
    }
    bound_skip_.fill(false);
    // Equalities: put them in the factorisation; dependent ones are checked at the end.
    int num_dependent = 0;
    for (int i = 0; i < ne; ++i) {
      eq_dep_[static_cast<std::size_t>(i)] = false;
      double eqnorm = 0.0;
      if constexpr (NE > 0) eqnorm = A.row(i).head(n).norm();
      if (!(eqnorm > ztol)) {
        eq_dep_[static_cast<std::size_t>(i)] = true;
        ++num_dependent;
        continue;
      }
      computeD(kEqBase + i, Side::Lower);
      if (isDependent()) {
        eq_dep_[static_cast<std::size_t>(i)] = true;
        ++num_dependent;
        continue;
      }
      addToFactorization(kEqBase + i, Side::Lower);
    }
    num_eq_active_ = q_;
    // Warm start: the given working set as equalities.
    if (warm != nullptr) {
      for (int i = 0; i < ni && q_ < n; ++i) {
        const Side s = warm->ineq[static_cast<std::size_t>(i)];
        if (s == Side::Inactive || skip_[static_cast<std::size_t>(i)]) continue;
        if ((s == Side::Lower && lo(i) == -kInf) || (s == Side::Upper && hi(i) == kInf)) continue;
        computeD(kInBase + i, s);
        if (isDependent()) continue;
        addToFactorization(kInBase + i, s);
        setWs(kInBase + i, s);
        ++iterations_;
      }
      for (int j = 0; j < n && q_ < n; ++j) {
        const Side s = warm->bound[static_cast<std::size_t>(j)];
        if (s == Side::Inactive) continue;
        if ((s == Side::Lower && lb(j) == -kInf) || (s == Side::Upper && ub(j) == kInf)) continue;
        computeD(kBdBase + j, s);
        if (isDependent()) continue;
        addToFactorization(kBdBase + j, s);
        setWs(kBdBase + j, s);
        ++iterations_;
      }
    }
    // Make the start dual feasible: drop the most negative inequality multiplier until none.
    for (;;) {
      computePrimalDual();
      int worst = -1;
      double wv = 0.0;
      for (int k = num_eq_active_; k < q_; ++k) {
        if (u_(k) < wv) {
          wv = u_(k);
          worst = k;
        }
      }
      if (worst < 0) break;
      dropActive(worst);
      if (++iterations_ > settings.max_iterations) return fail(QpStatus::MaxIterations, true);
    }

    // Goldfarb-Idnani main loop.
    for (;;) {
      int p;
      Side sp = Side::Inactive;
      double sval = 0.0;
      if (!mostViolated(p, sp, sval)) break;
      if (!x_.head(n).allFinite()) return fail(QpStatus::NumericalError, false);
      double uplus = 0.0;
      for (;;) {
        if (++iterations_ > settings.max_iterations) return fail(QpStatus::MaxIterations, true);
        computeD(p, sp);
        const int q = q_;
        z_.head(n).noalias() = J_.block(0, q, n, n - q) * d_.segment(q, n - q);
        if (q > 0) {
          r_.head(q) = d_.head(q);
          R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
        }
        // Dual (partial) step limit: first active inequality multiplier to hit zero.
        double t1 = kInf;
        int l = -1;
        for (int k = num_eq_active_; k < q; ++k) {
          if (r_(k) > 0.0) {
            const double ratio = std::fmax(u_(k), 0.0) / r_(k);
            if (ratio < t1) {
              t1 = ratio;
              l = k;
            }
          }
        }
        const bool dependent = isDependent();
        const double zn = d_.segment(q, n - q).squaredNorm();  // = z^T n
        const double t2 = dependent ? kInf : -sval / zn;       // full (primal) step
        const double t = std::fmin(t1, t2);
        if (t == kInf) {
          const double nrm = p < kBdBase ? (p < kInBase ? 1.0 : rownorm_(p - kInBase)) : 1.0;
          const double r0 = std::fabs(rhs(p, sp));
          if (p >= kInBase && p < kBdBase &&
              std::fabs(sval) / nrm <= settings.infeasibility_tol * std::fmax(1.0, r0 / nrm)) {
            skip_[static_cast<std::size_t>(p - kInBase)] = true;  // satisfied up to roundoff
            break;
          }
          if (p >= kBdBase && std::fabs(sval) <= settings.infeasibility_tol * std::fmax(1.0, r0)) {
            bound_skip_[static_cast<std::size_t>(p - kBdBase)] = true;
            break;
          }
          return fail(QpStatus::Infeasible, true);
        }
        if (t2 == kInf) {  // only a dual step, then drop the blocking constraint
          u_.head(q) -= t * r_.head(q);
          uplus += t;
          dropActive(l);
          continue;
        }
        x_.head(n) += t * z_.head(n);
        u_.head(q) -= t * r_.head(q);
        uplus += t;
        sval += t * zn;
        if (t2 <= t1) {  // full step: p becomes active
          addToFactorization(p, sp);
          u_(q_ - 1) = uplus;
          setWs(p, sp);
          break;
        }
        dropActive(l);  // partial step
      }
    }
    // Clean minimiser on the final active set, then check skipped dependent equalities.
    computePrimalDual();
    if (!x_.head(n).allFinite()) return fail(QpStatus::NumericalError, false);
    if (NE > 0 && num_dependent > 0) {
      for (int i = 0; i < ne; ++i) {
        if (!eq_dep_[static_cast<std::size_t>(i)]) continue;
        double res = 0.0, nrm = 1.0;
        if constexpr (NE > 0) {
          res = A.row(i).head(n).dot(x_.head(n)) - b(i);
          nrm = std::fmax(A.row(i).head(n).norm(), 1.0);
        }
        if (std::fabs(res) > 1e3 * settings.feasibility_tol * std::fmax(nrm, std::fabs(b(i)))) {
          return fail(QpStatus::Infeasible, true);
        }
      }
    }
    y_.setZero();
    lambda_.setZero();
    mu_.setZero();
    for (int k = 0; k < q_; ++k) {
      const int id = act_[k];
      const double sg = side_[k] == Side::Upper ? -1.0 : 1.0;
      if (id < kInBase) {
        if constexpr (NE > 0) y_(id) = u_(k);
      } else if (id < kBdBase) {
        if constexpr (NI > 0) lambda_(id - kInBase) = sg * u_(k);
      } else {
        mu_(id - kBdBase) = sg * u_(k);
      }
    }
    status_ = QpStatus::Optimal;
    return status_;
  }

  int n_ = NV, ne_ = NE, ni_ = NI, tail_ = 0;
  int q_ = 0, num_eq_active_ = 0, iterations_ = 0;
  QpStatus status_ = QpStatus::NotSolved;
  Mat<NV, NV, Dyn> L_, J_, R_;
  Vec<NV, Dyn> x_, u_, d_, z_, r_, w_, t_;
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
};

}  // namespace spwbc::qp
