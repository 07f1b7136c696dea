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

}  // namespace spwbc::test
