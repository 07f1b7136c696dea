#pragma once
// Test-only reference for the hierarchical QP of eq. 11 (Liang et al. 2025, Sec. IV-A):
// dynamic sizes, explicit slack variables, null spaces from a full SVD of the stacked equality
// matrix, and every level QP solved by a *primal* active-set method (Nocedal & Wright, Alg. 16.3)
// whose equality-constrained subproblems are solved through the full KKT matrix with a
// full-pivoting LU. Nothing here is shared with include/spwbc/qp (which uses a dual
// Goldfarb-Idnani method, Givens-updated factorisations and Householder null spaces).
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

namespace spwbc::test {

struct RefLevel {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::MatrixXd D;
  Eigen::VectorXd lo, hi;
};

struct RefResult {
  bool ok = false;
  Eigen::VectorXd xi;
  std::vector<Eigen::VectorXd> slacks;
};

/// Primal active set for min 1/2 y'Gy + c'y s.t. l <= N y <= u from a feasible y (modified in
/// place). Returns false if it did not converge.
inline bool refPrimalActiveSet(const Eigen::MatrixXd& G, const Eigen::VectorXd& c, const Eigen::MatrixXd& N,
                               const Eigen::VectorXd& l, const Eigen::VectorXd& u, Eigen::VectorXd& y) {
  const int n = static_cast<int>(y.size()), m = static_cast<int>(N.rows());
  std::vector<int> wrow, wsign;  // working set: row index and +1 (lower) / -1 (upper)
  const double tol = 1e-11;
  for (int i = 0; i < m; ++i) {  // start with the rows that are active at y
    const double v = N.row(i).dot(y);
    const double s = std::max(1.0, N.row(i).norm());
    if (std::isfinite(l(i)) && std::fabs(v - l(i)) <= tol * s * std::max(1.0, std::fabs(l(i)))) {
      // only if independent of the current working set
      Eigen::MatrixXd W(static_cast<int>(wrow.size()) + 1, n);
      for (size_t k = 0; k < wrow.size(); ++k) W.row(static_cast<int>(k)) = N.row(wrow[k]);
      W.row(static_cast<int>(wrow.size())) = N.row(i);
      if (Eigen::FullPivLU<Eigen::MatrixXd>(W).rank() == W.rows()) {
        wrow.push_back(i);
        wsign.push_back(1);
      }
    }
  }
  bool at_minimum = false;  // true after a full, unblocked step: y minimises on the working set
  for (int it = 0; it < 2000; ++it) {
    const int q = static_cast<int>(wrow.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + q);
    K.topLeftCorner(n, n) = G;
    for (int k = 0; k < q; ++k) {
      const Eigen::VectorXd nk = wsign[static_cast<size_t>(k)] * N.row(wrow[static_cast<size_t>(k)]).transpose();
      K.block(0, n + k, n, 1) = -nk;
      K.block(n + k, 0, 1, n) = nk.transpose();
    }
    rhs.head(n) = -(G * y + c);
    const Eigen::VectorXd sol = Eigen::FullPivLU<Eigen::MatrixXd>(K).solve(rhs);
    const Eigen::VectorXd p = sol.head(n);
    if (at_minimum || p.norm() <= 1e-10 * std::max(1.0, y.norm())) {
      at_minimum = false;
      y += p;  // tiny correction
      // Bland's rule: drop the wrong-sign multiplier with the smallest row index.
      int worst = -1;
      const double wv = -1e-14 * std::max(1.0, sol.tail(q).lpNorm<Eigen::Infinity>());
      for (int k = 0; k < q; ++k) {
        if (sol(n + k) < wv && (worst < 0 || wrow[static_cast<size_t>(k)] < wrow[static_cast<size_t>(worst)])) worst = k;
      }
      if (worst < 0) return true;
      wrow.erase(wrow.begin() + worst);
      wsign.erase(wsign.begin() + worst);
      continue;
    }
    double alpha = 1.0;
    int block = -1, bsign = 0;
    for (int i = 0; i < m; ++i) {
      bool inw = false;
      for (int k = 0; k < q; ++k) inw = inw || wrow[static_cast<size_t>(k)] == i;
      if (inw) continue;
      const double np = N.row(i).dot(p), v = N.row(i).dot(y);
      if (np < -1e-11 * N.row(i).norm() * p.norm() && std::isfinite(l(i))) {
        const double a = std::max(0.0, (l(i) - v) / np);
        if (a < alpha || (a == alpha && a == 0.0 && block < 0)) {
          alpha = a;
          block = i;
          bsign = 1;
        }
      } else if (np > 1e-11 * N.row(i).norm() * p.norm() && std::isfinite(u(i))) {
        const double a = std::max(0.0, (u(i) - v) / np);
        if (a < alpha || (a == alpha && a == 0.0 && block < 0)) {
          alpha = a;
          block = i;
          bsign = -1;
        }
      }
    }
    y += alpha * p;
    at_minimum = block < 0;
    if (block >= 0) {
      wrow.push_back(block);
      wsign.push_back(bsign);
    }
  }
  return false;
}

/// Eq. 11 with explicit slacks; regularisation 1/2 eps ||z||^2 per level (z in an orthonormal
/// null-space basis), hard variable bounds lb <= xi <= ub, as documented in docs/qp.md.
inline RefResult referenceHqp(const std::vector<RefLevel>& levels, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                              double eps, double rank_tol = 1e-9) {
  RefResult res;
  const int n = static_cast<int>(lb.size());
  Eigen::VectorXd xi = lb.cwiseMax(Eigen::VectorXd::Zero(n)).cwiseMin(ub);  // feasible start for level 0
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd stack(0, n);
  bool first = true;
  for (size_t i = 0; i < levels.size(); ++i) {
    const RefLevel& L = levels[i];
    const int k = static_cast<int>(Z.cols()), mi = static_cast<int>(L.D.rows());
    const int nv = k + mi;
    // variables y = (z, r)
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nv, nv);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(nv);
    const Eigen::MatrixXd B = L.A * Z;
    const Eigen::VectorXd base = first ? Eigen::VectorXd::Zero(n) : xi;  // level 0: xi = Z z, Z = I
    G.topLeftCorner(k, k) = B.transpose() * B + eps * Eigen::MatrixXd::Identity(k, k);
    c.head(k) = B.transpose() * (L.A * base - L.b);
    G.bottomRightCorner(mi, mi).setIdentity();
    // rows: previous levels (frozen slacks), bounds, own rows with slack
    std::vector<Eigen::VectorXd> rows;
    std::vector<double> rl, ru;
    for (size_t j = 0; j < i; ++j) {
      for (int t = 0; t < levels[j].D.rows(); ++t) {
        Eigen::VectorXd row = Eigen::VectorXd::Zero(nv);
        row.head(k) = (levels[j].D.row(t) * Z).transpose();
        const double v = levels[j].D.row(t).dot(base) + res.slacks[j](t);
        rows.push_back(row);
        rl.push_back(levels[j].lo(t) - v);
        ru.push_back(levels[j].hi(t) - v);
      }
    }
    for (int v = 0; v < n; ++v) {
      if (!std::isfinite(lb(v)) && !std::isfinite(ub(v))) continue;
      Eigen::VectorXd row = Eigen::VectorXd::Zero(nv);
      row.head(k) = Z.row(v).transpose();
      rows.push_back(row);
      rl.push_back(lb(v) - base(v));
      ru.push_back(ub(v) - base(v));
    }
    for (int t = 0; t < mi; ++t) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(nv);
      row.head(k) = (L.D.row(t) * Z).transpose();
      row(k + t) = 1.0;
      const double v = L.D.row(t).dot(base);
      rows.push_back(row);
      rl.push_back(L.lo(t) - v);
      ru.push_back(L.hi(t) - v);
    }
    Eigen::MatrixXd N(static_cast<int>(rows.size()), nv);
    Eigen::VectorXd l(N.rows()), u(N.rows());
    for (int r = 0; r < N.rows(); ++r) {
      N.row(r) = rows[static_cast<size_t>(r)].transpose();
      l(r) = rl[static_cast<size_t>(r)];
      u(r) = ru[static_cast<size_t>(r)];
    }
    // Feasible start: z = 0 (level 0: z = clamp(0, lb, ub)), r = distance to the own box.
    Eigen::VectorXd y = Eigen::VectorXd::Zero(nv);
    if (first) y.head(k) = xi;
    for (int t = 0; t < mi; ++t) {
      const double v = L.D.row(t).dot(Z * y.head(k) + base);
      y(k + t) = std::min(std::max(v, L.lo(t)), L.hi(t)) - v;
    }
    if (!refPrimalActiveSet(G, c, N, l, u, y)) return res;
    xi = base + Z * y.head(k);
    Eigen::VectorXd r(mi);
    for (int t = 0; t < mi; ++t) {
      const double v = L.D.row(t).dot(xi);
      r(t) = std::min(std::max(v, L.lo(t)), L.hi(t)) - v;
    }
    res.slacks.push_back(r);
    first = false;
    // N_i from an SVD of the stacked equality tasks of levels 0..i
    Eigen::MatrixXd S(stack.rows() + L.A.rows(), n);
    S << stack, L.A;
    stack = S;
    if (stack.rows() > 0) {
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(stack, Eigen::ComputeFullV);
      const Eigen::VectorXd sv = svd.singularValues();
      int rank = 0;
      const double smax = sv.size() > 0 ? sv(0) : 0.0;
      for (int s = 0; s < sv.size(); ++s) rank += sv(s) > rank_tol * smax && smax > 0;
      Z = svd.matrixV().rightCols(n - rank);
    }
  }
  res.xi = xi;
  res.ok = true;
  return res;
}

}  // namespace spwbc::test
