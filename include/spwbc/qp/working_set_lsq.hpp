#pragma once
// Equality-constrained regularised least squares on a given working set: the hot start of the
// hierarchical QP (hqp.hpp). With the previous tick's active rows as equalities and its active
// bounds as fixed variables, one level of eq. 11 is
//
//   min_z  1/2 ||M z - m||^2 + 1/2 eps ||z||^2    s.t.   N^T z = e   (oriented active rows),
//                                                        z_v = f_v   (active bounds, v fixed)
//
// (M: the level's task rows and its own soft rows that are active, whose slacks are eliminated:
// r_t = bound_t - D_t z, so their squared slack joins the objective). Null-space method on the
// free variables F:
//   N_F = Q [R; 0] (Householder QR of the k_F x q matrix N_F),  z_F = Q [R^{-T} e'; y],
//   y = argmin ||M_F Q_2 y - m'||^2 + eps ||y||^2        (Q orthogonal, so ||z_F||^2 splits),
// solved by the QR of [M_F Q_2; sqrt(eps) I] when M has at least as many rows as y has entries,
// else through the LQ form M_F Q_2 = [L 0] Q_P^T (y = Q_P [s; 0], s from the QR of
// [L; sqrt(eps) I]): the conditioning is that of M_F Q_2 (with the eps floor), never its square,
// so rank-deficient tasks are handled by the factorisation and eps only breaks ties.
// Multipliers from the stationarity condition M^T (M z - m) + eps z = N u + E mu:
//   u = R^{-1} (Q^T g_F)_{1..q},  mu_v = g_v - (N u)_v on the fixed variables.
// Returns false when N_F is numerically rank deficient (a dependent working set: the caller
// falls back to the active-set QP). Not a user type: views and sizes come from HqpT.
#include <spwbc/qp/storage.hpp>

#include <Eigen/Core>
#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <limits>

namespace spwbc::qp::detail {

/// Householder QR in place of the leading rows x cols block (rows >= cols): R in the upper
/// triangle, the reflectors' essential parts below it, their coefficients in tau.
inline void householderQrInPlace(MatMap m, int rows, int cols, double* tau, double* work) {
  for (int j = 0; j < cols; ++j) {
    double beta = 0.0;
    m.col(j).segment(j, rows - j).makeHouseholderInPlace(tau[j], beta);
    m(j, j) = beta;
    if (j + 1 < cols) {
      m.block(j, j + 1, rows - j, cols - j - 1)
          .applyHouseholderOnTheLeft(m.col(j).segment(j + 1, rows - j - 1), tau[j], work);
    }
  }
}
/// v <- Q^T v (transpose = true) or Q v for the Q of householderQrInPlace (rows x cols block).
inline void applyQ(const MatMap& qr, int rows, int cols, const double* tau, double* v, bool transpose, double* work) {
  VecMap vv = vmap(v, rows);
  for (int s = 0; s < cols; ++s) {
    const int j = transpose ? s : cols - 1 - s;
    vv.segment(j, rows - j).applyHouseholderOnTheLeft(qr.col(j).segment(j + 1, rows - j - 1), tau[j], work);
  }
}

/// min_s ||U s - c||^2 + eps ||s||^2 for the upper triangular n x n block U in rows 0..n-1 of
/// `a` (se = sqrt(eps); rows n..2n-1 of `a` are workspace, U is overwritten): the Householder QR
/// of [U; se I] that keeps its zeros. Column j's nonzeros below the diagonal are only the
/// regularisation rows 0..j (the diagonal entry and the fill of the earlier columns), so its
/// reflector has j + 2 entries and U's rows below j are never touched: ~2/3 n^3 flops instead of
/// the dense QR's ~10/3 n^3, the same orthogonal factorisation (R's conditioning is that of
/// [U; se I]). The right-hand side [c; 0] is transformed on the way (d: n entries of workspace)
/// and s overwrites c (back substitution with R; a zero pivot, possible only for se = 0, gives a
/// non-finite s, which the caller rejects).
inline void solveRegularizedTriangular(MatMap a, int n, double se, double* c, double* d) {
  for (int j = 0; j < n; ++j) {
    double* e = &a(n, j);
    std::fill_n(e, n, 0.0);
    e[j] = se;
    d[j] = 0.0;
  }
  for (int j = 0; j < n; ++j) {
    VecMap v = vmap(&a(n, j), j + 1);  // rows n..n+j of column j: the part the reflector eliminates
    const double tail = v.squaredNorm();
    if (!(tail > std::numeric_limits<double>::min())) continue;  // nothing below the diagonal
    const double x0 = a(j, j);
    double beta = std::sqrt(x0 * x0 + tail);
    if (x0 >= 0.0) beta = -beta;
    const double inv = 1.0 / (x0 - beta), tau = (beta - x0) / beta;
    v *= inv;  // the reflector [1; v]
    a(j, j) = beta;
    for (int col = j + 1; col < n; ++col) {
      VecMap w = vmap(&a(n, col), j + 1);
      const double t = tau * (a(j, col) + v.dot(w));
      a(j, col) -= t;
      w -= t * v;
    }
    VecMap dv = vmap(d, j + 1);
    const double t = tau * (c[j] + v.dot(dv));
    c[j] -= t;
    dv -= t * v;
  }
  VecMap cv = vmap(c, n);
  a.topLeftCorner(n, n).triangularView<Eigen::Upper>().solveInPlace(cv);
}

/// Workspaces of applyReflectorsRight (capacity at least): V n x r, T r x r, U r x n, W rows x r.
struct WyWorkspace {
  MatView V, T, U, W;
};
/// The compact WY factors of H_0 ... H_{r-1} = I - V T V^T (reflectors of householderQrInPlace,
/// n x r block of qr): V (n x r, unit lower trapezoidal), T (r x r upper triangular) and
/// U = T V(first:n, :)^T (r x (n - first)), so that (X H_0 ... H_{r-1})(:, first:n) =
/// X(:, first:n) - (X V) U.
inline void wyFactors(const MatMap& qr, const double* tau, int n, int r, int first, MatMap V, MatMap T, MatMap U) {
  for (int j = 0; j < r; ++j) {
    V.col(j).head(j).setZero();
    V(j, j) = 1.0;
    V.col(j).segment(j + 1, n - j - 1) = qr.col(j).segment(j + 1, n - j - 1);
  }
  for (int j = 0; j < r; ++j) {
    T(j, j) = tau[j];
    if (j == 0) continue;
    // T(0:j, j) = -tau_j T(0:j, 0:j) V(:, 0:j)^T v_j   (v_j is zero above row j)
    auto s = U.col(0).head(j);
    s.noalias() = V.block(j, 0, n - j, j).transpose() * V.col(j).segment(j, n - j);
    T.col(j).head(j).noalias() = T.topLeftCorner(j, j).triangularView<Eigen::Upper>() * s;
    T.col(j).head(j) *= -tau[j];
  }
  // U = T V(first:n, :)^T  (r x (n - first))
  U.topLeftCorner(r, n - first).noalias() =
      T.topLeftCorner(r, r).triangularView<Eigen::Upper>() * V.block(first, 0, n - first, r).transpose();
}

/// X <- X H_0 H_1 ... H_{r-1} for the reflectors of householderQrInPlace (n x r block of qr;
/// H_j = I - tau_j v_j v_j^T) in the compact WY form H_0 ... H_{r-1} = I - V T V^T (T upper
/// triangular, Schreiber & Van Loan 1989): matrix products instead of r rank-one updates
/// (X rows x n).
inline void applyReflectorsRight(MatMap X, int rows, int n, const MatMap& qr, const double* tau, int r,
                                 const WyWorkspace& ws) {
  if (r == 0 || rows == 0) return;
  MatMap V = ws.V.map(), T = ws.T.map(), U = ws.U.map(), W = ws.W.map();
  wyFactors(qr, tau, n, r, 0, V, T, U);
  auto Wb = W.topLeftCorner(rows, r);
  Wb.noalias() = X.topLeftCorner(rows, n) * V.topLeftCorner(n, r);
  X.topLeftCorner(rows, n).noalias() -= Wb * U.topLeftCorner(r, n);
}

/// A pivoted QR of the task's transpose computed by the caller, P^T Pi = Q_T R_T (reflectors
/// below the diagonal of qr, coefficients tau, column order perm: column i of P^T Pi is column
/// perm[i] of P^T; `rows` steps, all of them): with it the LQ form P = Pi [L 0] Q_T^T,
/// L = R_T^T, is not factorised again. solve() uses it only when P is the whole objective M (no
/// active row or bound, rows == M's rows < its columns).
struct PivotedLq {
  MatView qr;
  const double* tau = nullptr;
  const int* perm = nullptr;
  int rows = -1;  ///< < 0: none
};

/// Workspace views of the working-set solve (capacities: NV variables, MR objective rows).
struct WorkingSetLsq {
  int cap_v = 0, cap_r = 0;
  MatView MQ;  ///< MR x NV: M_F, then M_F Q
  MatView NT;  ///< NV x NV: N_F (one oriented active row per column), then its QR
  MatView S;   ///< (MR + NV) x NV: [M_F Q_2; sqrt(eps) I] or [L; sqrt(eps) I], then its QR
  MatView T;   ///< NV x MR: (M_F Q_2)^T, then its QR (the LQ form)
  double *tau_n = nullptr, *tau_s = nullptr, *tau_t = nullptr;
  double* work = nullptr;  ///< 2 (NV + MR) + 1: reflector scratch, then a right-hand side
  double* rhs = nullptr;   ///< MR + NV
  double* w = nullptr;     ///< NV
  WyWorkspace wy;          ///< V, T, U: NV x NV; W: MR x NV

  /// Solves the problem of the file comment. M (rows x k, column-major view), m (rows); the q
  /// active rows are columns of NT's source `Nrow(a, j)` (oriented normal a, variable j) with
  /// right-hand sides e; `free_idx` (nf entries) lists the free variables, z (k) holds the fixed
  /// values on entry and the solution on exit. u (q) receives the row multipliers.
  template <class NormalFn>
  bool solve(const MatMap& M, const double* m, int rows, int k, NormalFn&& normal, const double* e, int q,
             const int* free_idx, int nf, double eps, double* z, double* u, const PivotedLq& lq = PivotedLq{}) {
    if (q > nf || rows > cap_r || nf > cap_v) return false;
    MatMap MQm = MQ.map(), Nm = NT.map(), Sm = S.map(), Tm = T.map();
    // m' = m - M_fixed z_fixed, e' = e - N_fixed^T z_fixed
    VecMap r = vmap(rhs, rows);
    r = Eigen::Map<const Eigen::VectorXd>(m, rows);
    // the task's LQ form given (see below): M_F = M is not copied
    const bool shared = lq.rows == rows && q == 0 && nf == k && rows < nf;
    if (nf < k) r.noalias() -= M.topLeftCorner(rows, k) * vmap(z, k);  // the free entries of z are zero on entry
    if (!shared) {
      for (int c = 0; c < nf; ++c) MQm.col(c).head(rows) = M.col(free_idx[c]).head(rows);
    }
    for (int a = 0; a < q; ++a) {
      double ea = e[a];
      for (int c = 0; c < nf; ++c) Nm(c, a) = normal(a, free_idx[c]);
      for (int j = 0; j < k; ++j) {
        if (z[j] != 0.0) ea -= normal(a, j) * z[j];
      }
      w[a] = ea;
    }
    if (q > 0) {
      householderQrInPlace(Nm, nf, q, tau_n, work);
      double rmax = 0.0, rmin = kInf;
      for (int a = 0; a < q; ++a) {
        rmax = std::fmax(rmax, std::fabs(Nm(a, a)));
        rmin = std::fmin(rmin, std::fabs(Nm(a, a)));
      }
      if (!(rmin > 1e-9 * rmax)) return false;  // dependent working set
      // w = R^{-T} e',  M_F Q,  m' -= (M_F Q)_1 w
      VecMap wv = vmap(w, q);
      Nm.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(wv);
      applyReflectorsRight(MQm, rows, nf, Nm, tau_n, q, wy);
      r.noalias() -= MQm.topLeftCorner(rows, q) * wv;
    }
    const int ny = nf - q;
    double* zf = rhs + cap_r;  // [w; y], then z_F (nf <= cap_v entries)
    for (int a = 0; a < q; ++a) zf[a] = w[a];
    double* y = zf + q;
    const double se = std::sqrt(eps);
    if (ny > 0) {
      if (rows == 0) {
        std::fill_n(y, ny, 0.0);
      } else if (rows >= ny) {
        // QR of P = M_F Q_2 (rows x ny) = Q_P [R; 0], then the QR of [R; sqrt(eps) I] keeping its
        // zeros: together the QR of [P; sqrt(eps) I]
        Sm.topLeftCorner(rows, ny) = MQm.block(0, q, rows, ny);
        householderQrInPlace(Sm, rows, ny, tau_s, work);
        double* tv = work + cap_v + cap_r + 1;  // rows entries past the reflector scratch
        for (int i = 0; i < rows; ++i) tv[i] = rhs[i];
        applyQ(Sm, rows, ny, tau_s, tv, true, work);
        for (int i = 0; i < ny; ++i) y[i] = tv[i];
        solveRegularizedTriangular(Sm, ny, se, y, tv + rows);  // Q_P's reflectors no longer needed
      } else {
        // LQ form: P^T Pi = Q_T [R_T; 0] (QR of the ny x rows matrix P^T; Pi = I, or the caller's
        // pivoted QR), P = Pi [L 0] Q_T^T with L = R_T^T
        const MatMap Tq = shared ? lq.qr.map() : Tm;
        const double* tq = shared ? lq.tau : tau_t;
        if (!shared) {
          Tm.topLeftCorner(ny, rows) = MQm.block(0, q, rows, ny).transpose();
          householderQrInPlace(Tm, ny, rows, tau_t, work);
        }
        // min ||L s - Pi^T m'||^2 + eps ||s||^2 (L rows x rows, lower triangular): with rows and
        // columns reversed (J L J, J the exchange matrix) L is upper triangular.
        const int n = rows;
        for (int c = 0; c < n; ++c) {
          for (int i = 0; i <= c; ++i) Sm(i, c) = Tq(n - 1 - c, n - 1 - i);
          for (int i = c + 1; i < n; ++i) Sm(i, c) = 0.0;
        }
        double* tv = work + cap_v + cap_r + 1;
        for (int i = 0; i < n; ++i) tv[i] = rhs[shared ? lq.perm[n - 1 - i] : n - 1 - i];
        solveRegularizedTriangular(Sm, n, se, tv, tv + n);
        for (int i = 0; i < n; ++i) y[i] = tv[n - 1 - i];
        std::fill_n(y + rows, ny - rows, 0.0);
        applyQ(Tq, ny, rows, tq, y, false, work);
      }
    }
    if (q > 0) applyQ(Nm, nf, q, tau_n, zf, false, work);
    for (int c = 0; c < nf; ++c) z[free_idx[c]] = zf[c];
    // Gradient g = M^T (M z - m) + eps z (in rhs, k entries past the row residual) and u.
    VecMap res = vmap(rhs, rows);
    res.noalias() = M.topLeftCorner(rows, k) * vmap(z, k);
    res -= Eigen::Map<const Eigen::VectorXd>(m, rows);
    double* g = rhs + cap_r;
    VecMap gv = vmap(g, k);
    gv.noalias() = M.topLeftCorner(rows, k).transpose() * res;
    gv += eps * vmap(z, k);
    if (q > 0) {
      double* tq = w;
      for (int c = 0; c < nf; ++c) tq[c] = g[free_idx[c]];
      applyQ(Nm, nf, q, tau_n, tq, true, work);
      VecMap uv = vmap(u, q);
      uv = vmap(tq, q);
      Nm.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(uv);
    }
    return vmap(z, k).allFinite() && vmap(u, q).allFinite();
  }
  /// The gradient M^T (M z - m) + eps z of the last solve() (k entries).
  const double* gradient() const { return rhs + cap_r; }
};

}  // namespace spwbc::qp::detail
