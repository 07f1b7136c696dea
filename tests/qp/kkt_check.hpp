#pragma once
// KKT residuals of  min 1/2 x'Hx + g'x  s.t. A x = b, lo <= C x <= hi, lb <= x <= ub,
// computed from the problem data and the returned (x, y, lambda, mu) only; written independently
// of the solver (dense MatrixXd arithmetic, no solver internals).
// Convention: H x + g = A' y + C' lambda + mu, lambda_i >= 0 only at an active lower side,
// <= 0 only at an active upper side (same for mu and the bounds).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace spwbc::test {

inline constexpr double kHuge = 1e300;

struct KktResiduals {
  double primal = 0;          // max violation of A x = b, rows, bounds
  double stationarity = 0;    // ||H x + g - A'y - C'lambda - mu||_inf / scale
  double dual_sign = 0;       // max wrong-sign multiplier magnitude
  double complementarity = 0; // max |multiplier| * distance to the bound it pushes on
  double worst() const { return std::max({primal, stationarity, dual_sign, complementarity}); }
};

inline KktResiduals kktResiduals(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                                 const Eigen::VectorXd& b, const Eigen::MatrixXd& C, const Eigen::VectorXd& lo,
                                 const Eigen::VectorXd& hi, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                                 const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& lambda,
                                 const Eigen::VectorXd& mu) {
  KktResiduals r;
  const Eigen::VectorXd ax = A * x, cx = C * x;
  for (int i = 0; i < ax.size(); ++i) r.primal = std::max(r.primal, std::fabs(ax(i) - b(i)) / std::max(1.0, std::fabs(b(i))));
  auto side = [&](double v, double l, double h, double m) {
    const double sl = std::max(1.0, std::fabs(l)), sh = std::max(1.0, std::fabs(h));
    if (std::isfinite(l)) r.primal = std::max(r.primal, (l - v) / sl);
    if (std::isfinite(h)) r.primal = std::max(r.primal, (v - h) / sh);
    const double ms = std::max(1.0, std::fabs(m));
    (void)ms;
    if (m > 0) {  // pushes on the lower side
      if (!std::isfinite(l)) r.dual_sign = std::max(r.dual_sign, m);
      else r.complementarity = std::max(r.complementarity, m * std::fabs(v - l) / sl);
    } else if (m < 0) {
      if (!std::isfinite(h)) r.dual_sign = std::max(r.dual_sign, -m);
      else r.complementarity = std::max(r.complementarity, -m * std::fabs(h - v) / sh);
    }
  };
  for (int i = 0; i < cx.size(); ++i) side(cx(i), lo(i), hi(i), lambda(i));
  for (int j = 0; j < x.size(); ++j) side(x(j), lb(j), ub(j), mu(j));
  const Eigen::VectorXd grad = H * x + g;
  const Eigen::VectorXd st = grad - A.transpose() * y - C.transpose() * lambda - mu;
  const double scale = std::max({1.0, grad.lpNorm<Eigen::Infinity>(), g.lpNorm<Eigen::Infinity>()});
  r.stationarity = st.lpNorm<Eigen::Infinity>() / scale;
  return r;
}

/// Scaled KKT ratios with the scales that define QpStatus::Optimal (QpSettings::kkt_tol), computed
/// here from the data only (MatrixXd arithmetic, no solver internals):
///   primal: violation / max(1, |rhs|, ||row||, sum_j |row_j x_j|) for every row and bound; a row
///           with a nonzero multiplier must be tight on the side the multiplier pushes on;
///   stationarity: ||H x + g - A'y - C'lambda - mu||_inf / max(1, || |g| + |H||x| + |A'||y| + |C'||lambda| + |mu| ||_inf);
///   dual: a multiplier pushing on a side that is infinite or not tight, / max(1, max |multiplier|).
struct ScaledKkt {
  double primal = 0, stationarity = 0, dual = 0;
  double worst() const { return std::max({primal, stationarity, dual}); }
};

inline ScaledKkt scaledKkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                           const Eigen::VectorXd& b, const Eigen::MatrixXd& C, const Eigen::VectorXd& lo,
                           const Eigen::VectorXd& hi, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                           const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& lambda,
                           const Eigen::VectorXd& mu, double tol) {
  ScaledKkt r;
  const int n = static_cast<int>(x.size());
  double mscale = 1.0;
  if (y.size()) mscale = std::max(mscale, y.cwiseAbs().maxCoeff());
  if (lambda.size()) mscale = std::max(mscale, lambda.cwiseAbs().maxCoeff());
  if (mu.size()) mscale = std::max(mscale, mu.cwiseAbs().maxCoeff());
  auto rowScale = [&](const Eigen::RowVectorXd& row, double rhs) {
    return std::max({1.0, std::fabs(rhs), row.norm(), row.cwiseAbs().dot(x.cwiseAbs().transpose())});
  };
  for (int i = 0; i < A.rows(); ++i) {
    const Eigen::RowVectorXd row = A.row(i);
    r.primal = std::max(r.primal, std::fabs(row.dot(x.transpose()) - b(i)) / rowScale(row, b(i)));
  }
  auto side = [&](const Eigen::RowVectorXd& row, double l, double h, double m) {
    const double v = row.dot(x.transpose());
    const double sl = rowScale(row, std::isfinite(l) ? l : 0.0), sh = rowScale(row, std::isfinite(h) ? h : 0.0);
    const double vl = std::isfinite(l) ? (l - v) / sl : -kHuge, vh = std::isfinite(h) ? (v - h) / sh : -kHuge;
    r.primal = std::max({r.primal, vl, vh});
    if (m > 0 && !(std::isfinite(l) && std::fabs(vl) <= tol)) r.dual = std::max(r.dual, m / mscale);
    if (m < 0 && !(std::isfinite(h) && std::fabs(vh) <= tol)) r.dual = std::max(r.dual, -m / mscale);
  };
  for (int i = 0; i < C.rows(); ++i) side(C.row(i), lo(i), hi(i), lambda(i));
  for (int j = 0; j < n; ++j) side(Eigen::RowVectorXd::Unit(n, j), lb(j), ub(j), mu(j));
  const Eigen::VectorXd st = H * x + g - A.transpose() * y - C.transpose() * lambda - mu;
  const Eigen::VectorXd sc = g.cwiseAbs() + H.cwiseAbs() * x.cwiseAbs() + A.transpose().cwiseAbs() * y.cwiseAbs() +
                             C.transpose().cwiseAbs() * lambda.cwiseAbs() + mu.cwiseAbs();
  r.stationarity = st.lpNorm<Eigen::Infinity>() / std::max(1.0, sc.lpNorm<Eigen::Infinity>());
  return r;
}

}  // namespace spwbc::test
