// No-heap proof for DenseQp::solve and Hqp::solve (cold and warm) at the paper's sizes: Eigen's
// runtime malloc check (an eigen_assert, kept on in Release by the tests' -UNDEBUG) plus the
// counting allocation functions of tests/common; both must stay silent inside the hot path.
#include <spwbc/qp/dense_qp.hpp>
#include <spwbc/qp/hqp.hpp>

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "test_utils.hpp"

// The file's own scope: the QP tests share one unity-built translation unit (tests/CMakeLists.txt).
namespace test_qp_nomalloc {

using spwbc::qp::kInf;
using spwbc::qp::Level;
using spwbc::qp::QpStatus;

namespace {

// WBC-like structure: xi = [vdot, lambda_l (12), lambda_c (32)], see benchmarks/bench_qp.cpp.
template <class H>
void fillWbcLike(H& h, std::mt19937& rng) {
  constexpr int n = H::kNumVariables;
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  Eigen::Matrix<double, n, 1> xf = Eigen::Matrix<double, n, 1>::NullaryExpr([&] { return u(rng); });
  for (int i = n - 32; i < n; ++i) xf(i) = pos(rng) < 0.3 ? 0.0 : 50.0 * pos(rng);
  auto& L0 = h.template level<0>();
  L0.A = decltype(L0.A)::NullaryExpr([&] { return u(rng); });
  L0.A.row(3).setZero();  // padding row
  L0.b = L0.A * xf;
  L0.D = decltype(L0.D)::NullaryExpr([&] { return u(rng); });
  L0.lo = L0.D * xf;
  L0.hi = L0.lo;
  L0.lo.array() -= 0.5;
  L0.hi.array() += 0.5;
  auto& L1 = h.template level<1>();
  L1.A = decltype(L1.A)::NullaryExpr([&] { return u(rng); });
  L1.b = decltype(L1.b)::NullaryExpr([&] { return u(rng); });
  auto& L2 = h.template level<2>();
  L2.A.setZero();
  L2.A.rightCols(32).setIdentity();
  L2.b.setConstant(40.0);
  h.lb.setConstant(-kInf);
  h.ub.setConstant(kInf);
  h.lb.tail(32).setZero();
  h.ub.tail(32).setConstant(200.0);
}

template <class H>
void checkHqp(H& h) {
  std::mt19937 rng(spwbc::test::kSeed);
  for (int trial = 0; trial < 20; ++trial) {
    fillWbcLike(h, rng);
    long allocs = 0;
    QpStatus cold, warm;
    {
      spwbc::test::NoMallocScope scope;
      cold = h.solve(false);
      warm = h.solve(true);
      allocs = scope.allocations();
    }
    EXPECT_EQ(cold, QpStatus::Optimal);
    EXPECT_EQ(warm, QpStatus::Optimal);
    EXPECT_EQ(allocs, 0);
  }
}

}  // namespace

TEST(QpNoMalloc, DenseQp62) {
  static spwbc::qp::DenseQp<62, 18, 24> qp;
  std::mt19937 rng(spwbc::test::kSeed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    qp.H = Eigen::Matrix<double, 62, 62>::NullaryExpr([&] { return u(rng); });
    qp.H = (qp.H * qp.H.transpose()).eval();
    qp.H.diagonal().array() += 1.0;
    qp.g = Eigen::Matrix<double, 62, 1>::NullaryExpr([&] { return 10.0 * u(rng); });
    qp.A = decltype(qp.A)::NullaryExpr([&] { return u(rng); });
    qp.b.setZero();
    qp.C = decltype(qp.C)::NullaryExpr([&] { return u(rng); });
    qp.lo.setConstant(-1.0);
    qp.hi.setConstant(1.0);
    qp.lb.setConstant(-kInf);
    qp.lb.tail(32).setZero();
    long allocs = 0;
    QpStatus cold, warm;
    {
      spwbc::test::NoMallocScope scope;
      cold = qp.solve();
      warm = qp.solve(qp.workingSet());
      allocs = scope.allocations();
    }
    EXPECT_EQ(cold, QpStatus::Optimal);
    EXPECT_EQ(warm, QpStatus::Optimal);
    EXPECT_EQ(allocs, 0);
  }
}

TEST(QpNoMalloc, Hqp62And78) {
  using H62 = spwbc::qp::Hqp<62, Level<18, 24>, Level<10, 0>, Level<44, 0>>;
  using H78 = spwbc::qp::Hqp<78, Level<30, 24>, Level<10, 0>, Level<44, 0>>;
  static auto h62 = std::make_unique<H62>();  // allocated before the no-heap scopes
  static auto h78 = std::make_unique<H78>();
  checkHqp(*h62);
  checkHqp(*h78);
}

TEST(QpNoMalloc, BadInputPathsAreHeapFreeToo) {
  static spwbc::qp::Hqp<12, Level<3, 4>, Level<2, 0>> h;
  h.level<0>().A.setOnes();
  h.level<0>().b(0) = std::nan("");
  long allocs = 0;
  {
    spwbc::test::NoMallocScope scope;
    EXPECT_EQ(h.solve(), QpStatus::NonFiniteInput);
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_TRUE(h.solution().allFinite());
}
}  // namespace test_qp_nomalloc
