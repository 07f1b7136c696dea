// DenseQp (Goldfarb-Idnani): KKT conditions checked by independent code on thousands of random
// feasible problems, infeasibility detection, Hock-Schittkowski problems with published optima,
// a textbook QP, warm start == cold start, robustness (zero rows, redundant rows, NaN input),
// and the dynamic-storage instantiation.
#include <spwbc/qp/dense_qp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "kkt_check.hpp"
#include "test_utils.hpp"

// The file's own scope: the QP tests share one unity-built translation unit (tests/CMakeLists.txt).
namespace test_dense_qp {

using spwbc::qp::DenseQp;
using spwbc::qp::kInf;
using spwbc::qp::QpStatus;

namespace {

constexpr int kN = 12, kE = 4, kI = 10;
using Qp = DenseQp<kN, kE, kI>;

struct Sizes {
  int n, ne, ni;
};

// Random convex QP with a known feasible point xf; a fraction of rows/bounds is tight.
template <class QP>
Sizes randomFeasible(QP& qp, std::mt19937& rng, bool degenerate) {
  std::uniform_int_distribution<int> dn(2, kN);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const int n = dn(rng);
  const int ne = std::uniform_int_distribution<int>(0, std::min(kE, n - 1))(rng);
  const int ni = std::uniform_int_distribution<int>(0, kI)(rng);
  qp.setDimensions(n, ne, ni);
  Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n + 2, n, [&] { return u(rng); });
  qp.H.topLeftCorner(n, n) = M.transpose() * M + 0.05 * Eigen::MatrixXd::Identity(n, n);
  qp.g.head(n) = 5.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  for (int i = 0; i < ne; ++i) {
    qp.A.row(i).head(n) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
    if (degenerate && i > 0 && pos(rng) < 0.3) qp.A.row(i).head(n) = 2.0 * qp.A.row(i - 1).head(n);  // redundant
    if (degenerate && pos(rng) < 0.1) qp.A.row(i).head(n).setZero();                               // padding
    qp.b(i) = qp.A.row(i).head(n).dot(xf);
  }
  for (int i = 0; i < ni; ++i) {
    qp.C.row(i).head(n) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
    if (degenerate && i > 0 && pos(rng) < 0.2) qp.C.row(i).head(n) = qp.C.row(i - 1).head(n);  // redundant
    if (degenerate && pos(rng) < 0.1) qp.C.row(i).head(n).setZero();                            // padding
    const double v = qp.C.row(i).head(n).dot(xf);
    const double r = pos(rng);
    qp.lo(i) = r < 0.2 ? -kInf : v - (r < 0.5 ? 0.0 : pos(rng));
    qp.hi(i) = r > 0.8 ? kInf : v + (r > 0.6 ? 0.0 : pos(rng));
    if (pos(rng) < 0.05) qp.lo(i) = qp.hi(i) = v;  // two-sided equality row
  }
  for (int j = 0; j < n; ++j) {
    const double r = pos(rng);
    qp.lb(j) = r < 0.3 ? -kInf : xf(j) - pos(rng);
    qp.ub(j) = r > 0.7 ? kInf : xf(j) + pos(rng);
  }
  return {n, ne, ni};
}

template <class QP>
spwbc::test::KktResiduals kkt(const QP& qp, Sizes s) {
  const int n = s.n, ne = s.ne, ni = s.ni;
  return spwbc::test::kktResiduals(qp.H.topLeftCorner(n, n), qp.g.head(n), qp.A.topLeftCorner(ne, n), qp.b.head(ne),
                                   qp.C.topLeftCorner(ni, n), qp.lo.head(ni), qp.hi.head(ni), qp.lb.head(n),
                                   qp.ub.head(n), qp.x().head(n), qp.y().head(ne), qp.lambda().head(ni),
                                   qp.mu().head(n));
}

Qp& sharedQp() {
  static Qp qp;
  return qp;
}

}  // namespace

TEST(DenseQp, KktOnRandomFeasibleProblems) {
  std::mt19937 rng(spwbc::test::kSeed);
  auto& qp = sharedQp();
  spwbc::test::WorstError worst("DenseQp KKT residual (random feasible)");
  for (int trial = 0; trial < 4000; ++trial) {
    const Sizes s = randomFeasible(qp, rng, false);
    ASSERT_EQ(qp.solve(), QpStatus::Optimal) << "trial " << trial;
    const auto r = kkt(qp, s);
    worst.add(r.worst());
    ASSERT_LT(r.worst(), 1e-8) << "trial " << trial << " primal " << r.primal << " stat " << r.stationarity
                               << " sign " << r.dual_sign << " compl " << r.complementarity;
  }
}

TEST(DenseQp, KktOnDegenerateProblems) {
  std::mt19937 rng(spwbc::test::kSeed + 1);
  auto& qp = sharedQp();
  spwbc::test::WorstError worst("DenseQp KKT residual (redundant/zero rows)");
  for (int trial = 0; trial < 2000; ++trial) {
    const Sizes s = randomFeasible(qp, rng, true);
    ASSERT_EQ(qp.solve(), QpStatus::Optimal) << "trial " << trial;
    const auto r = kkt(qp, s);
    worst.add(r.worst());
    ASSERT_LT(r.worst(), 1e-8) << "trial " << trial;
  }
}

TEST(DenseQp, WarmStartGivesColdSolution) {
  std::mt19937 rng(spwbc::test::kSeed + 2);
  static Qp qp;
  std::normal_distribution<double> nd(0.0, 1e-3);
  spwbc::test::WorstError worst("DenseQp |x_warm - x_cold|");
  spwbc::test::WorstError worst_bad("DenseQp |x_warm(wrong ws) - x_cold|");
  int cold_total = 0, warm_total = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Sizes s = randomFeasible(qp, rng, false);
    ASSERT_EQ(qp.solve(), QpStatus::Optimal);
    const auto ws = qp.workingSet();
    // perturb the problem slightly; warm start from the old working set
    qp.g.head(s.n) += Eigen::VectorXd::NullaryExpr(s.n, [&] { return nd(rng); });
    ASSERT_EQ(qp.solve(), QpStatus::Optimal);
    const Eigen::VectorXd xc = qp.x().head(s.n);
    cold_total += qp.iterations();
    ASSERT_EQ(qp.solve(ws), QpStatus::Optimal);
    warm_total += qp.iterations();
    worst.add((qp.x().head(s.n) - xc).norm() / std::max(1.0, xc.norm()));
    EXPECT_LT(kkt(qp, s).worst(), 1e-8);
    // an arbitrary (wrong) working set must still give the same solution
    auto bad = ws;
    for (auto& v : bad.ineq) v = (rng() % 3 == 0) ? spwbc::qp::Side::Lower : spwbc::qp::Side::Inactive;
    for (auto& v : bad.bound) v = (rng() % 3 == 0) ? spwbc::qp::Side::Upper : spwbc::qp::Side::Inactive;
    ASSERT_EQ(qp.solve(bad), QpStatus::Optimal);
    worst_bad.add((qp.x().head(s.n) - xc).norm() / std::max(1.0, xc.norm()));
  }
  EXPECT_LT(worst.value(), 1e-9);
  EXPECT_LT(worst_bad.value(), 1e-9);
  std::printf("[ info     ] active-set changes: cold %d, warm %d over 1000 problems\n", cold_total, warm_total);
}

TEST(DenseQp, InfeasibleProblemsAreDetected) {
  std::mt19937 rng(spwbc::test::kSeed + 3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.1, 1.0);
  auto& qp = sharedQp();
  int detected = 0;
  const int trials = 1000;
  for (int trial = 0; trial < trials; ++trial) {
    Sizes s = randomFeasible(qp, rng, false);
    const int n = s.n;
    // make it infeasible: a row whose lower side exceeds its maximum over the bound box, or two
    // contradicting rows, or equalities that contradict the bounds.
    const int kind = trial % 3;
    if (kind == 0 || s.ni < 2) {
      for (int j = 0; j < n; ++j) {
        qp.lb(j) = -pos(rng);
        qp.ub(j) = pos(rng);
      }
      s.ni = std::max(s.ni, 1);
      qp.setDimensions(n, s.ne, s.ni);
      qp.C.row(0).head(n) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
      double mx = 0;
      for (int j = 0; j < n; ++j) mx += std::max(qp.C(0, j) * qp.lb(j), qp.C(0, j) * qp.ub(j));
      qp.lo(0) = mx + pos(rng);
      qp.hi(0) = kInf;
    } else if (kind == 1) {
      qp.C.row(1).head(n) = qp.C.row(0).head(n);
      qp.lo(0) = 1.0;
      qp.hi(0) = kInf;
      qp.lo(1) = -kInf;
      qp.hi(1) = 1.0 - pos(rng);
    } else {
      s.ne = std::min(n, kE);
      qp.setDimensions(n, s.ne, s.ni);
      for (int j = 0; j < n; ++j) {
        qp.lb(j) = 0.0;
        qp.ub(j) = 1.0;
      }
      qp.A.row(0).head(n).setOnes();
      qp.b(0) = n + pos(rng);  // sum x = more than n with 0 <= x <= 1
      for (int i = 1; i < s.ne; ++i) {
        qp.A.row(i).head(n) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
        qp.b(i) = u(rng);
      }
    }
    const QpStatus st = qp.solve();
    detected += st == QpStatus::Infeasible;
    EXPECT_EQ(st, QpStatus::Infeasible) << "trial " << trial << " kind " << kind;
    EXPECT_TRUE(qp.x().allFinite());
  }
  std::printf("[ info     ] infeasible detected %d / %d\n", detected, trials);
}

// Hock & Schittkowski, "Test Examples for Nonlinear Programming Codes" (1981).
TEST(DenseQp, HockSchittkowski21) {
  static DenseQp<2, 0, 1> qp;  // min 0.01 x1^2 + x2^2 - 100, 10 x1 - x2 >= 10, 2<=x1<=50, -50<=x2<=50
  qp.H << 0.02, 0, 0, 2;
  qp.g.setZero();
  qp.C << 10, -1;
  qp.lo << 10;
  qp.hi << kInf;
  qp.lb << 2, -50;
  qp.ub << 50, 50;
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.objective() - 100.0, -99.96, 1e-10);
  EXPECT_NEAR(qp.x()(0), 2.0, 1e-10);
  EXPECT_NEAR(qp.x()(1), 0.0, 1e-10);
}

TEST(DenseQp, HockSchittkowski35) {
  static DenseQp<3, 0, 1> qp;  // f = 9 - 8x1 - 6x2 - 4x3 + 2x1^2 + 2x2^2 + x3^2 + 2x1x2 + 2x1x3
  qp.H << 4, 2, 2, 2, 4, 0, 2, 0, 2;
  qp.g << -8, -6, -4;
  qp.C << 1, 1, 2;  // x1 + x2 + 2 x3 <= 3
  qp.lo << -kInf;
  qp.hi << 3;
  qp.lb.setZero();
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.objective() + 9.0, 1.0 / 9.0, 1e-12);
  EXPECT_NEAR(qp.x()(0), 4.0 / 3.0, 1e-10);
  EXPECT_NEAR(qp.x()(1), 7.0 / 9.0, 1e-10);
  EXPECT_NEAR(qp.x()(2), 4.0 / 9.0, 1e-10);
}

TEST(DenseQp, HockSchittkowski76) {
  static DenseQp<4, 0, 3> qp;  // f = x1^2 + .5x2^2 + x3^2 + .5x4^2 - x1x3 + x3x4 - x1 - 3x2 + x3 - x4
  qp.H << 2, 0, -1, 0, 0, 1, 0, 0, -1, 0, 2, 1, 0, 0, 1, 1;
  qp.g << -1, -3, 1, -1;
  qp.C << 1, 2, 1, 1, 3, 1, 2, -1, 0, 1, 4, 0;
  qp.lo << -kInf, -kInf, 1.5;
  qp.hi << 5, 4, kInf;
  qp.lb.setZero();
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.objective(), -4.6818181818181818, 1e-10);  // published: -4.681818181
  EXPECT_NEAR(qp.x()(0), 0.2727272727, 1e-8);
  EXPECT_NEAR(qp.x()(1), 2.0909090909, 1e-8);
  EXPECT_NEAR(qp.x()(2), 0.0, 1e-8);
  EXPECT_NEAR(qp.x()(3), 0.5454545454, 1e-8);
}

TEST(DenseQp, HockSchittkowski118) {
  static DenseQp<15, 0, 17> qp;
  qp.H.setZero();
  qp.g.setZero();
  for (int k = 0; k < 5; ++k) {
    qp.H(3 * k, 3 * k) = 2 * 0.0001;
    qp.H(3 * k + 1, 3 * k + 1) = 2 * 0.0001;
    qp.H(3 * k + 2, 3 * k + 2) = 2 * 0.00015;
    qp.g(3 * k) = 2.3;
    qp.g(3 * k + 1) = 1.7;
    qp.g(3 * k + 2) = 2.2;
  }
  qp.C.setZero();
  int r = 0;
  for (int j = 1; j <= 4; ++j) {  // 0 <= x_{3j+i} - x_{3j-3+i} + 7 <= 13/14/13
    const double up[3] = {13, 14, 13};
    for (int i = 0; i < 3; ++i, ++r) {
      qp.C(r, 3 * j + i) = 1;
      qp.C(r, 3 * j - 3 + i) = -1;
      qp.lo(r) = -7;
      qp.hi(r) = up[i] - 7;
    }
  }
  const double demand[5] = {60, 50, 70, 85, 100};
  for (int k = 0; k < 5; ++k, ++r) {
    qp.C.block(r, 3 * k, 1, 3).setOnes();
    qp.lo(r) = demand[k];
    qp.hi(r) = kInf;
  }
  qp.lb.setZero();
  qp.lb.head(3) << 8, 43, 3;
  qp.ub.head(3) << 21, 57, 16;
  for (int k = 1; k < 5; ++k) qp.ub.segment(3 * k, 3) << 90, 120, 60;
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.objective(), 664.8204500, 1e-6);
  Eigen::Matrix<double, 15, 1> xs;
  xs << 8, 49, 3, 1, 56, 0, 1, 63, 6, 3, 70, 12, 5, 77, 18;
  EXPECT_LT((qp.x() - xs).norm(), 1e-8);
}

// Nocedal & Wright, Numerical Optimization (2006), Example 16.4: x* = (1.4, 1.7).
TEST(DenseQp, NocedalWrightExample16_4) {
  static DenseQp<2, 0, 3> qp;
  qp.setLeastSquares(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 2.5));
  qp.C << 1, -2, -1, -2, -1, 2;
  qp.lo << -2, -6, -2;
  qp.hi.setConstant(kInf);
  qp.lb.setZero();
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.x()(0), 1.4, 1e-12);
  EXPECT_NEAR(qp.x()(1), 1.7, 1e-12);
  EXPECT_NEAR(qp.lambda()(0), 0.4, 1e-12);  // N&W give 0.8 for f without the 1/2
}

TEST(DenseQp, StatusesOnBadInput) {
  static DenseQp<3, 1, 2> qp;
  auto reset = [&] {
    qp.H.setIdentity();
    qp.g.setOnes();
    qp.A << 1, 1, 1;
    qp.b << 1;
    qp.C.setZero();
    qp.lo.setConstant(-kInf);
    qp.hi.setConstant(kInf);
    qp.lb.setConstant(-kInf);
    qp.ub.setConstant(kInf);
  };
  reset();
  EXPECT_EQ(qp.solve(), QpStatus::Optimal);
  qp.g(1) = std::nan("");
  EXPECT_EQ(qp.solve(), QpStatus::NonFiniteInput);
  EXPECT_TRUE(qp.x().allFinite());
  reset();
  qp.H(2, 2) = kInf;
  EXPECT_EQ(qp.solve(), QpStatus::NonFiniteInput);
  reset();
  qp.lo(0) = std::nan("");
  EXPECT_EQ(qp.solve(), QpStatus::NonFiniteInput);
  reset();
  qp.lb(0) = 1;
  qp.ub(0) = 0;
  EXPECT_EQ(qp.solve(), QpStatus::InvalidBounds);
  reset();
  qp.H(1, 1) = -1;
  EXPECT_EQ(qp.solve(), QpStatus::NotConvex);
  EXPECT_TRUE(qp.x().allFinite());
  reset();
  qp.H.setZero();  // singular; fixed by regularisation
  qp.settings.hessian_regularization = 1e-6;
  EXPECT_EQ(qp.solve(), QpStatus::Optimal);
  qp.settings.hessian_regularization = 0.0;
  reset();
  // all-zero padding rows: feasible ones are ignored, infeasible ones reported
  qp.lo << -1, 0;
  qp.hi << 1, 0;
  EXPECT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_EQ(qp.lambda()(0), 0.0);
  EXPECT_EQ(qp.lambda()(1), 0.0);
  qp.lo(1) = 0.5;
  qp.hi(1) = 1.0;
  EXPECT_EQ(qp.solve(), QpStatus::Infeasible);
  reset();
  qp.A.setZero();
  qp.b << 0;  // zero equality row, consistent
  EXPECT_EQ(qp.solve(), QpStatus::Optimal);
  qp.b << 1;
  EXPECT_EQ(qp.solve(), QpStatus::Infeasible);
  reset();
  qp.settings.max_iterations = 0;
  qp.C << 1, 0, 0, 0, 1, 0;
  qp.lo << 5, 5;
  EXPECT_EQ(qp.solve(), QpStatus::MaxIterations);
  EXPECT_TRUE(qp.x().allFinite());
  qp.settings.max_iterations = 1000;
  EXPECT_STREQ(spwbc::qp::to_string(QpStatus::Infeasible), "Infeasible");
  static_assert(spwbc::qp::to_string(QpStatus::Optimal)[0] == 'O');
}

TEST(DenseQp, DynamicStorageMatchesFixed) {
  std::mt19937 rng(spwbc::test::kSeed + 4);
  auto& qp = sharedQp();
  static DenseQp<kN, kE, kI, true> dq;
  spwbc::test::WorstError worst("DenseQp fixed vs dynamic storage");
  for (int trial = 0; trial < 300; ++trial) {
    const Sizes s = randomFeasible(qp, rng, false);
    dq.H = qp.H;
    dq.g = qp.g;
    dq.A = qp.A;
    dq.b = qp.b;
    dq.C = qp.C;
    dq.lo = qp.lo;
    dq.hi = qp.hi;
    dq.lb = qp.lb;
    dq.ub = qp.ub;
    dq.setDimensions(s.n, s.ne, s.ni);
    ASSERT_EQ(qp.solve(), QpStatus::Optimal);
    ASSERT_EQ(dq.solve(), QpStatus::Optimal);
    worst.add((qp.x().head(s.n) - dq.x().head(s.n)).norm());
  }
  EXPECT_LT(worst.value(), 1e-12);
}

// HS268 (Hock & Schittkowski 1981; Schittkowski 1987): f = x'Dx - 2d'x + 14463 with an
// ill-conditioned D (eigenvalues 2.6e-2..3.0e4), 5 inequalities; f* = 0 at x* = (1, 2, -1, 3, -4).
TEST(DenseQp, HockSchittkowski268IllConditioned) {
  static DenseQp<5, 0, 5> qp;
  Eigen::Matrix<double, 5, 5> D;
  D << 10197, -12454, -1013, 1948, 329, -12454, 20909, -1733, -4914, -186, -1013, -1733, 1755, 1089, -174, 1948,
      -4914, 1089, 1515, -22, 329, -186, -174, -22, 27;
  Eigen::Matrix<double, 5, 1> d;
  d << -9170, 17099, -2271, -4336, -43;
  qp.H = 2.0 * D;
  qp.g = -2.0 * d;
  qp.C << -1, -1, -1, -1, -1, 10, 10, -3, 5, 4, -8, 1, -2, -5, 3, 8, -1, 2, 5, -3, -4, -2, 3, -5, 1;
  qp.lo << -5, 20, -40, 11, -30;
  qp.hi.setConstant(kInf);
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  Eigen::Matrix<double, 5, 1> xs;
  xs << 1, 2, -1, 3, -4;
  // measured |f - f*| 9.1e-12 (f* = 0 after cancelling 14463) and |x - x*| 9.0e-13 (cond(D) 1.2e6)
  EXPECT_NEAR(qp.objective() + 14463.0, 0.0, 1e-10);
  EXPECT_LT((qp.x() - xs).norm(), 1e-11);
}

// HS51: min (x1-x2)^2 + (x2+x3-2)^2 + (x4-1)^2 + (x5-1)^2, x1 + 3x2 = 4, x3 + x4 - 2x5 = 0,
// x2 - x5 = 0; x* = (1,1,1,1,1), f* = 0. The Hessian is singular (4 squares in 5 variables):
// least-squares form with the QR factor and eps = 1e-12 as a tie-breaker only.
TEST(DenseQp, HockSchittkowski51SemidefiniteLeastSquares) {
  static DenseQp<5, 3, 0> qp;
  Eigen::Matrix<double, 4, 5> M;
  M << 1, -1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  Eigen::Vector4d v(0, 2, 1, 1);
  qp.A << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
  qp.b << 4, 0, 0;
  qp.setLeastSquares(Eigen::MatrixXd(M), Eigen::VectorXd(v), 1e-12);
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_LT((qp.x() - Eigen::Matrix<double, 5, 1>::Ones()).norm(), 1e-9);
  // Without a factor and without eps the Hessian is singular: NotConvex, not a wrong answer.
  qp.H = M.transpose() * M;
  EXPECT_EQ(qp.solve(), QpStatus::NotConvex);
}

// LICQ violated and ties: min 1/2||x - (1,1)||^2 s.t. x1 <= 0, x2 <= 0, x1 + x2 <= 0, and the same
// rows duplicated: x* = 0 (three or six active normals in 2-D, multipliers not unique). Any
// multiplier vector returned must satisfy the KKT conditions.
TEST(DenseQp, DegenerateVertexLicqViolated) {
  static DenseQp<2, 0, 6> qp;
  qp.setLeastSquares(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 1.0));
  qp.C << 1, 0, 0, 1, 1, 1, 1, 0, 2, 2, 0, 3;
  qp.lo.setConstant(-kInf);
  qp.hi.setZero();
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_LT(qp.x().norm(), 1e-14);
  const auto r = spwbc::test::kktResiduals(qp.H, qp.g, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), qp.C, qp.lo, qp.hi,
                                           qp.lb, qp.ub, qp.x(), Eigen::VectorXd(0), qp.lambda(), qp.mu());
  EXPECT_LT(r.worst(), 1e-12);
  // ties in the active set: the same vertex from a wrong working set
  spwbc::qp::WorkingSet<2, 6> ws;
  ws.clear();
  ws.ineq[3] = spwbc::qp::Side::Upper;
  ws.ineq[4] = spwbc::qp::Side::Upper;
  ASSERT_EQ(qp.solve(ws), QpStatus::Optimal);
  EXPECT_LT(qp.x().norm(), 1e-14);
}

// Goldfarb & Idnani's own degenerate example class: an objective whose unconstrained minimum is a
// vertex where a redundant constraint is tight (zero multiplier, tie between add and drop).
// min 1/2||x - (1, 0)||^2, x1 <= 1, x1 + x2 <= 1, x1 - x2 <= 1: x* = (1, 0), multipliers 0.
TEST(DenseQp, TightRedundantConstraintsAtTheUnconstrainedMinimum) {
  static DenseQp<2, 0, 3> qp;
  qp.setLeastSquares(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 0.0));
  qp.C << 1, 0, 1, 1, 1, -1;
  qp.lo.setConstant(-kInf);
  qp.hi.setOnes();
  ASSERT_EQ(qp.solve(), QpStatus::Optimal);
  EXPECT_NEAR(qp.x()(0), 1.0, 1e-14);
  EXPECT_NEAR(qp.x()(1), 0.0, 1e-14);
  EXPECT_LT(qp.lambda().cwiseAbs().maxCoeff(), 1e-14);
}
}  // namespace test_dense_qp
