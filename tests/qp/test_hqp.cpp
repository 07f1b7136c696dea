// Hierarchical QP (eq. 11): agreement with the independent explicit-slack reference of
// reference_hqp.hpp on random problems, hierarchy properties checked directly (higher-level
// equality residuals unchanged by lower levels, frozen slacks), robustness (rank-deficient and
// redundant tasks, infeasible levels, zero padding rows, NaN input), warm start == cold start.
#include <spwbc/qp/hqp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "reference_hqp.hpp"
#include "test_utils.hpp"

// The file's own scope: the QP tests share one unity-built translation unit (tests/CMakeLists.txt).
namespace test_hqp {

using spwbc::qp::Hqp;
using spwbc::qp::HqpDynamic;
using spwbc::qp::kInf;
using spwbc::qp::Level;
using spwbc::qp::QpStatus;

namespace {

constexpr int kN = 12;
using H3 = Hqp<kN, Level<4, 6>, Level<3, 3>, Level<5, 2>>;

struct Options {
  bool rank_deficient = false;  // duplicated / dependent equality rows
  bool zero_rows = false;       // padding rows
  bool infeasible = false;      // contradicting inequalities inside a level
};

template <class HQP>
void randomHqp(HQP& h, std::mt19937& rng, Options o) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
  auto fill = [&](auto& L) {
    const int me = static_cast<int>(L.A.rows()), mi = static_cast<int>(L.D.rows());
    for (int i = 0; i < me; ++i) {
      L.A.row(i) = Eigen::RowVectorXd::NullaryExpr(kN, [&] { return u(rng); });
      if (o.rank_deficient && i > 0 && pos(rng) < 0.4) L.A.row(i) = -1.5 * L.A.row(i - 1);
      if (o.zero_rows && pos(rng) < 0.2) L.A.row(i).setZero();
      L.b(i) = L.A.row(i).dot(xf) + 0.5 * u(rng);  // tasks conflict with each other a little
    }
    for (int i = 0; i < mi; ++i) {
      L.D.row(i) = Eigen::RowVectorXd::NullaryExpr(kN, [&] { return u(rng); });
      if (o.zero_rows && pos(rng) < 0.2) L.D.row(i).setZero();
      const double v = L.D.row(i).dot(xf);
      const double r = pos(rng);
      L.lo(i) = r < 0.2 ? -kInf : v - 0.3 * pos(rng);
      L.hi(i) = r > 0.8 ? kInf : v + 0.3 * pos(rng);
      if (o.zero_rows && L.D.row(i).norm() == 0 && pos(rng) < 0.5) {
        L.lo(i) = 0.2;  // infeasible padding row: the slack absorbs it
        L.hi(i) = 0.4;
      }
    }
    if (o.infeasible && mi >= 2) {  // two rows that contradict each other
      L.D.row(1) = L.D.row(0);
      L.lo(0) = L.D.row(0).dot(xf) + 0.5;
      L.hi(0) = kInf;
      L.lo(1) = -kInf;
      L.hi(1) = L.D.row(0).dot(xf) - 0.5;
    }
  };
  fill(h.template level<0>());
  fill(h.template level<1>());
  fill(h.template level<2>());
  for (int j = 0; j < kN; ++j) {
    const double r = pos(rng);
    h.lb(j) = r < 0.5 ? -kInf : xf(j) - 0.5 * pos(rng);
    h.ub(j) = r < 0.5 ? kInf : xf(j) + 0.5 * pos(rng);
  }
}

template <class HQP>
std::vector<spwbc::test::RefLevel> toReference(const HQP& h) {
  std::vector<spwbc::test::RefLevel> ls;
  auto add = [&](const auto& L) { ls.push_back({L.A, L.b, L.D, L.lo, L.hi}); };
  add(h.template level<0>());
  add(h.template level<1>());
  add(h.template level<2>());
  return ls;
}

// Same problem data (3 levels and the bounds) in another HQP of the same layout.
template <class HQP1, class HQP2>
void copyProblem(HQP1& dst, const HQP2& src) {
  auto copy = [](auto& d, const auto& s) {
    d.A = s.A;
    d.b = s.b;
    d.D = s.D;
    d.lo = s.lo;
    d.hi = s.hi;
  };
  copy(dst.template level<0>(), src.template level<0>());
  copy(dst.template level<1>(), src.template level<1>());
  copy(dst.template level<2>(), src.template level<2>());
  dst.lb = src.lb;
  dst.ub = src.ub;
}

H3& shared() {
  static H3 h;
  return h;
}

void compareWithReference(Options o, unsigned seed, int trials, const char* name, double eps, double tol = 1e-8) {
  std::mt19937 rng(seed);
  auto& h = shared();
  h.settings.regularization = eps;
  spwbc::test::WorstError worst_x(std::string(name) + " |xi - xi_ref|");
  spwbc::test::WorstError worst_r(std::string(name) + " |slack - slack_ref|");
  int ref_failures = 0;
  for (int trial = 0; trial < trials; ++trial) {
    randomHqp(h, rng, o);
    ASSERT_EQ(h.solve(false), QpStatus::Optimal) << "trial " << trial << " level " << h.failedLevel();
    const auto ref = spwbc::test::referenceHqp(toReference(h), h.lb, h.ub, eps);
    if (!ref.ok) {  // the primal reference can cycle on degenerate vertices; counted, bounded below
      ++ref_failures;
      continue;
    }
    const double ex = (h.solution() - ref.xi).norm() / std::max(1.0, ref.xi.norm());
    double er = (h.level<0>().slack - ref.slacks[0]).norm();
    er = std::max(er, (h.level<1>().slack - ref.slacks[1]).norm());
    er = std::max(er, (h.level<2>().slack - ref.slacks[2]).norm());
    worst_x.add(ex);
    worst_r.add(er);
    ASSERT_LT(ex, tol) << "trial " << trial;
    ASSERT_LT(er, tol) << "trial " << trial;
  }
  std::printf("[ info     ] %s: reference did not converge on %d of %d problems\n", name, ref_failures, trials);
  EXPECT_LE(ref_failures, trials / 100);
  h.settings.regularization = spwbc::qp::HqpSettings{}.regularization;
}

}  // namespace

TEST(Hqp, AgreesWithExplicitSlackReference) {
  compareWithReference({}, spwbc::test::kSeed, 1500, "Hqp vs reference (eps 1e-6)", 1e-6);
}
// With the default eps = 1e-8 the level QPs have condition numbers ~1e8 and both solvers are
// accurate to ~1e-8 only (conditioning limit, not an algorithmic difference).
TEST(Hqp, AgreesWithReferenceDefaultRegularisation) {
  compareWithReference({}, spwbc::test::kSeed + 9, 1500, "Hqp vs reference (eps 1e-8)", 1e-8, 1e-7);
}
TEST(Hqp, AgreesWithReferenceLargerRegularisation) {
  compareWithReference({}, spwbc::test::kSeed + 10, 500, "Hqp vs reference (eps 1e-4)", 1e-4);
}
TEST(Hqp, AgreesWithReferenceRankDeficientTasks) {
  Options o;
  o.rank_deficient = true;
  compareWithReference(o, spwbc::test::kSeed + 11, 800, "Hqp vs reference (rank-deficient, eps 1e-6)", 1e-6);
}
TEST(Hqp, AgreesWithReferenceZeroRowsAndInfeasibleLevels) {
  Options o;
  o.zero_rows = true;
  o.infeasible = true;
  compareWithReference(o, spwbc::test::kSeed + 12, 800, "Hqp vs reference (padding, infeasible, eps 1e-6)", 1e-6);
}

// Properties of eq. 11 checked directly on the solution, without the reference.
TEST(Hqp, HierarchyProperties) {
  std::mt19937 rng(spwbc::test::kSeed + 20);
  auto& h = shared();
  spwbc::test::WorstError worst("Hqp higher-level equality residual change");
  static Hqp<kN, Level<4, 6>> h0;  // level 0 alone
  static Hqp<kN, Level<4, 6>, Level<3, 3>> h01;
  for (int trial = 0; trial < 500; ++trial) {
    Options o;
    o.infeasible = trial % 2 == 0;
    randomHqp(h, rng, o);
    h0.level<0>() .A = h.level<0>().A;
    h0.level<0>().b = h.level<0>().b;
    h0.level<0>().D = h.level<0>().D;
    h0.level<0>().lo = h.level<0>().lo;
    h0.level<0>().hi = h.level<0>().hi;
    h0.lb = h.lb;
    h0.ub = h.ub;
    ASSERT_EQ(h.solve(), QpStatus::Optimal);
    ASSERT_EQ(h0.solve(), QpStatus::Optimal);
    const auto& L0 = h.level<0>();
    // level-0 task residual and slacks are frozen by the lower levels
    const Eigen::VectorXd r_full = L0.A * h.solution() - L0.b;
    const Eigen::VectorXd r_0 = L0.A * h0.solution() - L0.b;
    worst.add((r_full - r_0).norm());
    EXPECT_LT((r_full - r_0).norm(), 1e-8);
    EXPECT_LT((L0.slack - h0.level<0>().slack).norm(), 1e-8);
    // every level's rows hold with its slacks, bounds hold
    const Eigen::VectorXd dx = L0.D * h.solution() + L0.slack;
    for (int t = 0; t < dx.size(); ++t) {
      EXPECT_GE(dx(t), L0.lo(t) - 1e-9);
      EXPECT_LE(dx(t), L0.hi(t) + 1e-9);
    }
    EXPECT_TRUE(((h.solution() - h.lb).array() >= -1e-9).all());
    EXPECT_TRUE(((h.ub - h.solution()).array() >= -1e-9).all());
    if (o.infeasible) {
      EXPECT_GT(L0.slack.norm(), 0.5);  // contradicting rows 0.5 apart on each side
    }
    (void)h01;
  }
}

namespace {
struct SequenceCounts {
  long it_warm = 0, it_cold = 0, hot_levels = 0, levels = 0;  ///< after the first step of each sequence
};
// 100 sequences of 10 slowly varying problems, as in a control loop: `make(cold)` sets a new one,
// `step(cold)` moves it; each solved cold and warm (warm.settings decide how), the distance of the
// two solutions into worst.
template <class Make, class Step>
void warmColdSequences(H3& warm, H3& cold, Make&& make, Step&& step, spwbc::test::WorstError& worst,
                       SequenceCounts& n) {
  for (int seq = 0; seq < 100; ++seq) {
    make(cold);
    warm.reset();
    for (int s = 0; s < 10; ++s) {
      if (s > 0) step(cold);
      copyProblem(warm, cold);
      ASSERT_EQ(cold.solve(false), QpStatus::Optimal);
      ASSERT_EQ(warm.solve(true), QpStatus::Optimal);
      if (s > 0) {
        n.it_warm += warm.totalIterations();
        n.it_cold += cold.totalIterations();
        n.hot_levels += warm.hotLevels();
        n.levels += H3::kNumLevels;
      }
      worst.add((warm.solution() - cold.solution()).norm());
    }
  }
}
}  // namespace

// Warm starts along slowly varying sequences give the cold solution: the active-set warm start
// (hot_start = false) and the hot start (working_set_lsq.hpp), which solves each level on the
// previous working set by another factorisation and keeps it only if it is optimal.
TEST(Hqp, WarmStartGivesColdSolution) {
  struct Case {
    bool hot;
    double eps, ftol, bound;
    const char* name;
  };
  // bounds 1.6-17x the measured worst (6.3e-10, 6.3e-10, 2.9e-12); these tails move by several times
  // with any change of rounding (eps-only directions), the bulk does not (median 1e-11)
  for (const Case c : {Case{false, 1e-8, 1e-9, 3e-9, "Hqp |xi_warm - xi_cold| (active-set warm start)"},
                       Case{true, 1e-8, 1e-9, 1e-9, "Hqp |xi_hot - xi_cold| (hot start, eps 1e-8)"},
                       Case{true, 1e-4, 1e-9, 5e-11, "Hqp |xi_hot - xi_cold| (hot start, eps 1e-4)"}}) {
    std::mt19937 rng(spwbc::test::kSeed + 30);
    std::normal_distribution<double> nd(0.0, 1e-3);
    static H3 warm, cold;
    warm.settings.hot_start = c.hot;
    warm.settings.qp.feasibility_tol = cold.settings.qp.feasibility_tol = c.ftol;
    warm.settings.regularization = cold.settings.regularization = c.eps;
    spwbc::test::WorstError worst(c.name);
    SequenceCounts n;
    ASSERT_NO_FATAL_FAILURE(warmColdSequences(
        warm, cold,
        [&](H3& h) {
          randomHqp(h, rng, {});
          h.settings.regularization = c.eps;
        },
        [&](H3& h) {
          h.level<0>().b += Eigen::VectorXd::NullaryExpr(4, [&] { return nd(rng); });
          h.level<1>().b += Eigen::VectorXd::NullaryExpr(3, [&] { return nd(rng); });
          h.level<0>().lo.array() += nd(rng);
        },
        worst, n));
    EXPECT_LT(worst.value(), c.bound);
    if (c.hot) {
      EXPECT_GT(n.hot_levels, n.levels / 2);  // the hot start does the work on most levels
    } else {
      EXPECT_EQ(n.hot_levels, 0);
    }
    std::printf("[ info     ] %s: active-set changes after the first step: cold %ld, warm %ld; hot levels %ld of %ld\n",
                c.name, n.it_cold, n.it_warm, n.hot_levels, n.levels);
  }
}

// The hot start on problems with all-zero (padding) task and inequality rows, some of them
// infeasible padding rows that the slacks absorb: the zero rows of A_i are left out of A_i Z, and
// the hot start solves on the compacted rows; it gives the cold solution along slowly varying
// sequences.
TEST(Hqp, HotStartWithPaddingRowsGivesColdSolution) {
  std::mt19937 rng(spwbc::test::kSeed + 53);
  std::normal_distribution<double> nd(0.0, 1e-3);
  static H3 warm, cold;
  spwbc::test::WorstError worst("Hqp |xi_hot - xi_cold| (padding rows)");
  SequenceCounts n;
  long padded = 0;
  ASSERT_NO_FATAL_FAILURE(warmColdSequences(
      warm, cold,
      [&](H3& h) {
        randomHqp(h, rng, {false, true, false});
        padded += (h.level<0>().A.rowwise().norm().array() == 0.0).count() +
                  (h.level<1>().A.rowwise().norm().array() == 0.0).count();
      },
      [&](H3& h) {
        for (int i = 0; i < 4; ++i) {
          if (h.level<0>().A.row(i).norm() > 0.0) h.level<0>().b(i) += nd(rng);
        }
        h.level<0>().lo.array() += nd(rng);
      },
      worst, n));
  EXPECT_GT(padded, 50);  // the sequences do have padding task rows at levels 0 and 1
  EXPECT_GT(n.hot_levels, n.levels / 2);
  // measured 8.7e-9 (6.6e-9 with the zero rows kept in A_i Z): directions that only eps = 1e-8
  // fixes, whose tails move with any change of rounding (as in WarmStartGivesColdSolution)
  EXPECT_LT(worst.value(), 3e-8);
  std::printf("[ info     ] padding rows: %ld zero task rows, hot levels %ld of %ld\n", padded, n.hot_levels, n.levels);
}

// A middle level whose task rows are all zero (its objective is a constant) and whose
// inequality rows are real, on a null space of dimension k > 0: the hot start's level QP then has
// no task row at all (no A_i Z, no pivoted QR, Z unchanged for the level below). Along slowly
// varying sequences every hot solution agrees with the independent eq. 11 reference.
TEST(Hqp, HotStartWithAnAllZeroMiddleLevel) {
  std::mt19937 rng(spwbc::test::kSeed + 54);
  std::normal_distribution<double> nd(0.0, 1e-3);
  static H3 h;
  const double eps = h.settings.regularization;
  spwbc::test::WorstError worst("Hqp |xi_hot - xi_ref| (all-zero middle level)");
  long hot_levels = 0, levels = 0, ref_failures = 0;
  for (int seq = 0; seq < 100; ++seq) {
    randomHqp(h, rng, {});
    h.level<1>().A.setZero();
    h.reset();
    for (int s = 0; s < 10; ++s) {
      if (s > 0) {
        h.level<0>().b += Eigen::VectorXd::NullaryExpr(4, [&] { return nd(rng); });
        h.level<1>().lo.array() += nd(rng);
        h.level<1>().hi.array() += nd(rng);
      }
      ASSERT_EQ(h.solve(true), QpStatus::Optimal) << "sequence " << seq << " step " << s;
      ASSERT_GT(h.level<1>().num_variables, 0);
      EXPECT_EQ(h.level<1>().nullspace_dim, h.level<1>().num_variables);  // no task rows: Z unchanged
      const auto ref = spwbc::test::referenceHqp(toReference(h), h.lb, h.ub, eps);
      if (!ref.ok) {
        ++ref_failures;
        continue;
      }
      worst.add((h.solution() - ref.xi).norm() / std::max(1.0, ref.xi.norm()));
      if (s > 0) {
        levels += H3::kNumLevels;
        hot_levels += h.hotLevels();
      }
    }
  }
  EXPECT_LT(worst.value(), 4e-10);  // measured 3.9e-11 (the spec is compareWithReference's 1e-8)
  EXPECT_LE(ref_failures, 10);
  EXPECT_GT(hot_levels, levels / 2);  // the hot start does the work on most levels
  std::printf("[ info     ] all-zero middle level: hot levels %ld of %ld, reference failed on %ld\n", hot_levels, levels,
              ref_failures);
}

TEST(Hqp, HotStartReleasesASoftRowThatNoLongerBinds) {
  // Regression (found in review): one soft row 10 z >= lo. At lo = 1 the row binds with a positive
  // slack and stays in the working set; at lo = -1, -10, -100 it no longer binds (the optimum is
  // z = 0), but with the row kept active the hot solution 10 z = lo sits O(eps) on the wrong
  // side of its slack's sign, which a tolerance on that sign accepted (z = lo / 10 on every later
  // call). The sign is required exactly: hot == cold.
  static Hqp<1, Level<0, 1>> hot, cold;
  hot.level<0>().D(0, 0) = cold.level<0>().D(0, 0) = 10.0;
  for (double lo : {1.0, -1.0, -10.0, -100.0, -100.0}) {
    hot.level<0>().lo(0) = cold.level<0>().lo(0) = lo;
    ASSERT_EQ(hot.solve(true), QpStatus::Optimal);
    ASSERT_EQ(cold.solve(false), QpStatus::Optimal);
    EXPECT_NEAR(hot.solution()(0), cold.solution()(0), 1e-12) << "lo = " << lo;
    EXPECT_NEAR(cold.solution()(0), lo > 0 ? lo / 10.0 : 0.0, 1e-8) << "lo = " << lo;
  }
}

TEST(Hqp, RegularizedTriangularSolveMatchesDenseQr) {
  // The hot start's structured QR of [U; sqrt(eps) I] (U upper triangular; working_set_lsq.hpp)
  // against Eigen's dense Householder QR of the stacked matrix (independent code) on random,
  // rank-deficient (zero rows and columns) and badly scaled U. The difference in s relative to a
  // least-squares solve's forward error scale cond (||s|| + ||c|| / sigma_min) (cond =
  // ||U|| / sqrt(eps) + 1, sigma_min >= sqrt(eps)): measured worst 3.1e-16; bound 3e-15.
  std::mt19937 rng(spwbc::test::kSeed + 77);
  std::normal_distribution<double> nd;
  std::uniform_int_distribution<int> pick(0, 3);
  spwbc::test::WorstError worst("Hqp structured [U; se I] solve vs dense QR / cond");
  Eigen::MatrixXd a(60, 30);
  Eigen::VectorXd c(30), d(30);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 30;
    const double se = std::pow(10.0, -4.0 + 4.0 * (trial % 5) / 4.0);  // 1e-4 ... 1
    Eigen::MatrixXd U = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) U(i, j) = nd(rng);
    const int kind = pick(rng);
    if (kind == 1) U.row(n / 2).setZero();                       // rank deficient
    if (kind == 2) U.col(n / 2).setZero();
    if (kind == 3) U *= std::pow(10.0, -6.0 + 8.0 * (trial % 7) / 6.0);  // scale 1e-6 ... 1e2
    Eigen::VectorXd rhs(n);
    for (int i = 0; i < n; ++i) rhs(i) = nd(rng);
    Eigen::MatrixXd stack(2 * n, n);
    stack << U, se * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd full = Eigen::VectorXd::Zero(2 * n);
    full.head(n) = rhs;
    const Eigen::VectorXd ref = stack.householderQr().solve(full);
    a.setConstant(std::nan(""));  // rows n..2n-1 are workspace, nothing else is read
    a.topLeftCorner(n, n) = U;
    c.head(n) = rhs;
    spwbc::qp::detail::solveRegularizedTriangular(spwbc::qp::detail::MatMap(a.data(), 60, 30, Eigen::OuterStride<>(60)), n, se, c.data(), d.data());
    // forward error of a least-squares solve: u cond (||s|| + ||r|| / sigma_min), sigma_min >= se
    const double cond = U.norm() / se + 1.0;
    worst.add((c.head(n) - ref).norm() / (cond * (ref.norm() + rhs.norm() / se)));
  }
  EXPECT_LE(worst.value(), 3e-15);
}

// One variable: level 0's row z >= 0, level 1's task z = b (b set by the test): with b < 0 the row
// becomes an active hard row of level 1.
namespace {
using RowThatTurnsActive = Hqp<1, Level<0, 1>, Level<1, 0>>;
void setRowThatTurnsActive(RowThatTurnsActive& h) {
  h.level<0>().D(0, 0) = 1.0;
  h.level<0>().lo(0) = 0.0;
  h.level<1>().A(0, 0) = 1.0;
}
}  // namespace

TEST(Hqp, HotStartRepairsOneWorkingSetChange) {
  // Level 0's row z >= 0 is a hard row at level 1 (z = t): with t < 0 it becomes active, with t > 0
  // inactive again. The hot start makes that one change itself (add, then drop, then add) instead
  // of falling back: both levels hot on every later call, one working-set change per call, the
  // active-set QP's solution. (With HqpSettings::hot_repairs = 0 level 1 falls back: checked.)
  static RowThatTurnsActive hot, cold;
  setRowThatTurnsActive(hot);
  setRowThatTurnsActive(cold);
  for (int repairs : {3, 0}) {
    hot.settings.hot_repairs = repairs;
    hot.reset();
    int call = 0;
    for (double t : {1.0, -1.0, 1.0, -2.0}) {
      hot.level<1>().b(0) = cold.level<1>().b(0) = t;
      ASSERT_EQ(hot.solve(true), QpStatus::Optimal);
      ASSERT_EQ(cold.solve(false), QpStatus::Optimal);
      EXPECT_NEAR(hot.solution()(0), std::max(t, 0.0), 1e-7) << "t = " << t;  // eps = 1e-8 shrinks z = t
      EXPECT_NEAR(hot.solution()(0), cold.solution()(0), 1e-12) << "t = " << t;
      if (call++ == 0) continue;
      EXPECT_EQ(hot.hotLevels(), repairs > 0 ? 2 : 1) << "t = " << t;
      if (repairs > 0) EXPECT_EQ(hot.totalIterations(), 1) << "t = " << t;
    }
  }
}

// Three variables, level 0: the equality x2 = 0 (so Z != I below it) and the row x0 + x1 >= 0;
// the hard bound x1 <= 0.5; level 1: the tasks x0 = t, x1 = s and a soft row x0 - x1 <= 10 that
// never binds (an own row of the level QP, which the inserted hard rows move down). At level 1
// the row and the bound are hard rows of the null space that the hot start keeps out of its level
// QP while they are inactive (checked on xi) and adds when violated.
namespace {
using HardRowsBelowAnEquality = Hqp<3, Level<1, 1>, Level<2, 1>>;
void setHardRowsBelowAnEquality(HardRowsBelowAnEquality& h) {
  h.level<0>().A << 0.0, 0.0, 1.0;
  h.level<0>().b << 0.0;
  h.level<0>().D << 1.0, 1.0, 0.0;
  h.level<0>().lo << 0.0;
  h.level<1>().A << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  h.level<1>().D << 1.0, -1.0, 0.0;
  h.level<1>().hi << 10.0;
  h.ub(1) = 0.5;
}
}  // namespace

TEST(Hqp, HotStartAddsAndDropsHardRowsBelowAnEqualityLevel) {
  static HardRowsBelowAnEquality hot, cold;
  setHardRowsBelowAnEquality(hot);
  setHardRowsBelowAnEquality(cold);
  struct Call {
    double t, s, x0, x1;  // task and the solution (analytic)
  };
  // nothing active; the row active (projection of (-0.5, 0.3) on x0 + x1 = 0); dropped again; the
  // bound active; dropped again: one working-set change per call, made by the hot start (both
  // levels hot; with the check of the rows outside the level QP removed, calls 2 and 4 return the
  // unconstrained task, checked)
  int call = 0;
  spwbc::test::WorstError diff("Hqp |xi_hot - xi_cold| (hard rows below an equality level)");
  for (const Call c : {Call{1.0, 0.2, 1.0, 0.2}, Call{-0.5, 0.3, -0.4, 0.4}, Call{1.0, 0.2, 1.0, 0.2},
                       Call{0.2, 0.8, 0.2, 0.5}, Call{0.2, 0.3, 0.2, 0.3}}) {
    hot.level<1>().b << c.t, c.s;
    cold.level<1>().b << c.t, c.s;
    ASSERT_EQ(hot.solve(true), QpStatus::Optimal);
    ASSERT_EQ(cold.solve(false), QpStatus::Optimal);
    EXPECT_NEAR(hot.solution()(0), c.x0, 1e-7) << "call " << call;  // eps = 1e-8 shrinks the step
    EXPECT_NEAR(hot.solution()(1), c.x1, 1e-7) << "call " << call;
    EXPECT_NEAR(hot.solution()(2), 0.0, 1e-12);
    diff.add((hot.solution() - cold.solution()).norm());
    if (call++ == 0) continue;
    EXPECT_EQ(hot.hotLevels(), 2) << "call " << call;
    EXPECT_EQ(hot.totalIterations(), 1) << "call " << call;
  }
  EXPECT_LT(diff.value(), 4e-15);  // measured 4.0e-16: the same level QPs, other factorisations
}

// A repair changes the working set at every defect the check found, at once: two bounds that turn
// active together (level 0, Z = I: fixed variables), one dropped and one added, two dropped; and
// two lazy hard rows that turn violated together below an equality level (inserted by one repair).
// Each call is solved hot with one repair of all its changes (kChanges), gives the analytic
// optimum x = min(t, 0.5) and the cold solution; with hot_repair_candidates = 1 the calls with two
// changes fall back.
using BlockBounds = Hqp<3, Level<3, 0>>;
using BlockLazy = Hqp<3, Level<1, 2>, Level<2, 0>>;
TEST(Hqp, HotStartRepairsSeveralDefectsAtOnce) {
  static BlockBounds hb, cb;
  static BlockLazy hl, cl;
  for (BlockBounds* h : {&hb, &cb}) {
    h->level<0>().A.setIdentity();
    h->ub.setConstant(0.5);
  }
  for (BlockLazy* h : {&hl, &cl}) {
    h->level<0>().A << 0.0, 0.0, 1.0;  // x2 = 0: Z is a product factor from here on
    h->level<0>().D << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
    h->level<0>().hi << 0.5, 0.5;  // x0, x1 <= 0.5: hard rows of level 1, not in its QP until violated
    h->level<1>().A << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  }
  spwbc::test::WorstError diff("Hqp |xi_hot - xi_cold| (block repairs)");
  for (const int candidates : {4, 1}) {
    hb.settings.hot_repair_candidates = hl.settings.hot_repair_candidates = candidates;
    hb.reset();
    hl.reset();
    int call = 0;
    // nothing active; two turn active; both dropped; one added; that one dropped and the other added
    constexpr int kChanges[] = {0, 2, 2, 1, 2};
    for (const Eigen::Vector2d& t : {Eigen::Vector2d(0.2, 0.2), Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(0.2, 0.2),
                                    Eigen::Vector2d(1.0, 0.2), Eigen::Vector2d(0.2, 1.0)}) {
      hb.level<0>().b << t, 0.0;
      cb.level<0>().b = hb.level<0>().b;
      hl.level<1>().b = t;
      cl.level<1>().b = t;
      ASSERT_EQ(hb.solve(true), QpStatus::Optimal);
      ASSERT_EQ(cb.solve(false), QpStatus::Optimal);
      ASSERT_EQ(hl.solve(true), QpStatus::Optimal);
      ASSERT_EQ(cl.solve(false), QpStatus::Optimal);
      const Eigen::Vector3d x(std::min(t(0), 0.5), std::min(t(1), 0.5), 0.0);
      EXPECT_LT((hb.solution() - x).norm(), 3e-8) << "call " << call;  // eps = 1e-8 shrinks the step
      EXPECT_LT((hl.solution() - x).norm(), 3e-8) << "call " << call;
      diff.add((hb.solution() - cb.solution()).norm());
      diff.add((hl.solution() - cl.solution()).norm());
      const int changes = kChanges[call];
      if (call++ == 0) continue;
      if (candidates >= changes) {
        EXPECT_EQ(hb.hotLevels(), 1) << "call " << call;
        EXPECT_EQ(hb.totalIterations(), changes) << "call " << call;
        EXPECT_EQ(hl.hotLevels(), 2) << "call " << call;
        EXPECT_EQ(hl.totalIterations(), changes) << "call " << call;
      } else {
        EXPECT_EQ(hb.hotLevels(), 0) << "call " << call;  // two defects: the active-set QP's work
        EXPECT_EQ(hl.hotLevels(), 1) << "call " << call;  // level 0 stays hot
      }
    }
  }
  EXPECT_LT(diff.value(), 1e-14);
}

// The basis of the null space after the last solve (formed from the product form of Z on demand):
// orthonormal, annihilated by the equality rows of the levels that updated it, of the dimension
// an SVD gives.
TEST(Hqp, NullspaceBasisIsOrthonormalAndAnnihilatesTheEqualities) {
  std::mt19937 rng(spwbc::test::kSeed + 47);
  static H3 h;
  spwbc::test::WorstError orth("Hqp Z^T Z - I"), null("Hqp |[A_0; A_1] Z| / |[A_0; A_1]|");
  for (int trial = 0; trial < 200; ++trial) {
    randomHqp(h, rng, {trial % 2 == 1, false, false});
    ASSERT_EQ(h.solve(trial % 3 != 0), QpStatus::Optimal);
    Eigen::MatrixXd A(7, kN);
    A << h.level<0>().A, h.level<1>().A;
    const Eigen::MatrixXd Z = h.nullspaceBasis();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
    int rank = 0;
    for (int i = 0; i < svd.singularValues().size(); ++i) rank += svd.singularValues()(i) > 1e-9 * svd.singularValues()(0);
    ASSERT_EQ(Z.cols(), kN - rank) << "trial " << trial;
    orth.add((Z.transpose() * Z - Eigen::MatrixXd::Identity(Z.cols(), Z.cols())).norm());
    null.add((A * Z).norm() / A.norm());
  }
  // measured 1.0e-15 and 3.7e-16: rounding of Householder products on 12 variables
  EXPECT_LT(orth.value(), 1e-14);
  EXPECT_LT(null.value(), 4e-15);
}

TEST(Hqp, HotStartRepairsStayWithinTheIterationBudget) {
  // Found in review: the repairs are active-set changes and count against max_total_iterations.
  // With a budget of 0 the row that becomes active cannot be added by a repair: the level falls
  // back to the active-set QP, which reports MaxIterations like the cold solve (not Optimal).
  static RowThatTurnsActive hot, cold;
  setRowThatTurnsActive(hot);
  setRowThatTurnsActive(cold);
  hot.level<1>().b(0) = cold.level<1>().b(0) = 1.0;
  ASSERT_EQ(hot.solve(true), QpStatus::Optimal);
  hot.settings.max_total_iterations = cold.settings.max_total_iterations = 0;
  hot.level<1>().b(0) = cold.level<1>().b(0) = -1.0;
  EXPECT_EQ(cold.solve(false), QpStatus::MaxIterations);
  EXPECT_EQ(hot.solve(true), QpStatus::MaxIterations);
}

TEST(Hqp, HotStartAcceptsExactZeroMultipliers) {
  // Found in review: two bounds active at z = 0 whose multipliers are exactly 0 (the task's
  // optimum sits on them) satisfy the optimality conditions; the hot start keeps them (both
  // levels hot, no change) instead of counting them as defects and falling back on every call.
  static Hqp<3, Level<0, 1>, Level<2, 0>> h;
  h.level<1>().A.setZero();
  h.level<1>().A(0, 0) = h.level<1>().A(1, 1) = 1.0;
  h.lb(0) = h.lb(1) = 0.0;
  for (double t : {-1.0, 0.0, 0.0, -1.0, 0.0}) {
    h.level<1>().b.setConstant(t);
    ASSERT_EQ(h.solve(true), QpStatus::Optimal);
    EXPECT_NEAR(h.solution()(0), 0.0, 1e-12);
    if (t == 0.0) {
      EXPECT_EQ(h.hotLevels(), 2);
      EXPECT_EQ(h.totalIterations(), 0);
    }
  }
}

TEST(Hqp, NonFiniteInputGivesStatusNotNaN) {
  std::mt19937 rng(spwbc::test::kSeed + 40);
  auto& h = shared();
  randomHqp(h, rng, {});
  ASSERT_EQ(h.solve(), QpStatus::Optimal);
  h.level<1>().b(0) = std::nan("");
  EXPECT_EQ(h.solve(), QpStatus::NonFiniteInput);
  EXPECT_EQ(h.failedLevel(), 1);
  EXPECT_TRUE(h.solution().allFinite());
  h.level<1>().b(0) = 0.0;
  h.level<2>().D(0, 3) = kInf;
  EXPECT_EQ(h.solve(), QpStatus::NonFiniteInput);
  EXPECT_TRUE(h.solution().allFinite());
  h.level<2>().D(0, 3) = 0.0;
  h.lb(0) = std::nan("");
  EXPECT_EQ(h.solve(), QpStatus::NonFiniteInput);
  EXPECT_TRUE(h.solution().allFinite());
  h.lb(0) = 1.0;
  h.ub(0) = 0.0;
  EXPECT_EQ(h.solve(), QpStatus::InvalidBounds);
  h.lb(0) = -kInf;
  h.ub(0) = kInf;
  h.level<0>().lo(0) = 1.0;
  h.level<0>().hi(0) = 0.0;
  EXPECT_EQ(h.solve(), QpStatus::InvalidBounds);
  h.level<0>().lo(0) = -kInf;
  EXPECT_EQ(h.solve(), QpStatus::Optimal);
}

TEST(Hqp, AllZeroLevelsAndFullRankTop) {
  static Hqp<6, Level<6, 2>, Level<3, 0>, Level<0, 0>> h;  // level 0 fixes everything
  std::mt19937 rng(spwbc::test::kSeed + 50);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  h.level<0>().A = Eigen::MatrixXd::NullaryExpr(6, 6, [&] { return u(rng); }) + 3.0 * Eigen::MatrixXd::Identity(6, 6);
  h.level<0>().b.setOnes();
  h.level<1>().A.setZero();  // padding-only level
  h.level<1>().b.setZero();
  ASSERT_EQ(h.solve(), QpStatus::Optimal);
  EXPECT_EQ(h.nullspaceDim(), 0);
  EXPECT_EQ(h.level<0>().rank, 6);  // level 0 is not the last level
  const Eigen::MatrixXd A0 = h.level<0>().A;
  const Eigen::VectorXd xs = A0.colPivHouseholderQr().solve(h.level<0>().b);
  EXPECT_LT((h.solution() - xs).norm(), 1e-6);  // eps = 1e-8 ridge bias only
}

// The heap-backed storage runs the same algorithm on other buffers: its solutions are checked
// against the independent eq. 11 reference (reference_hqp.hpp), as the fixed storage's are in
// HqpRandom.*, and against the fixed storage's (a stride or capacity mix-up shows as a difference).
TEST(Hqp, DynamicStorageMatchesFixed) {
  std::mt19937 rng(spwbc::test::kSeed + 60);
  auto& h = shared();
  static HqpDynamic<kN, Level<4, 6>, Level<3, 3>, Level<5, 2>> d;
  const double eps = h.settings.regularization;
  spwbc::test::WorstError worst("Hqp fixed vs dynamic storage");
  spwbc::test::WorstError worst_ref("Hqp dynamic storage vs reference |xi - xi_ref|");
  int ref_failures = 0;
  for (int trial = 0; trial < 200; ++trial) {
    randomHqp(h, rng, {});
    copyProblem(d, h);
    ASSERT_EQ(h.solve(), QpStatus::Optimal);
    ASSERT_EQ(d.solve(), QpStatus::Optimal);
    worst.add((h.solution() - d.solution()).norm());
    const auto ref = spwbc::test::referenceHqp(toReference(d), d.lb, d.ub, eps);
    if (!ref.ok) {  // the primal reference can cycle on degenerate vertices (counted in HqpRandom.*)
      ++ref_failures;
      continue;
    }
    worst_ref.add((d.solution() - ref.xi).norm() / std::max(1.0, ref.xi.norm()));
  }
  EXPECT_LT(worst.value(), 1e-9);
  EXPECT_LT(worst_ref.value(), 1.5e-9);  // measured 1.4e-10 (the spec is compareWithReference's 1e-8)
  EXPECT_LE(ref_failures, 2);
}

// Level 0 with inequality rows only leaves xi* != 0 and Z = I: level 1 must bound xi* + z, not z.
// x0 + x1 >= 1 gives xi* = (0.5, 0.5) (smallest step); the task x0 = 1 of level 1 then stops at
// the hard bound x0 <= 0.6 (a shift error would return x0 = 1.0).
TEST(Hqp, BoundsBelowAnInequalityOnlyLevel) {
  static Hqp<2, Level<0, 1>, Level<1, 0>> h;
  h.level<0>().D << 1.0, 1.0;
  h.level<0>().lo << 1.0;
  h.level<0>().hi << kInf;
  h.level<1>().A << 1.0, 0.0;
  h.level<1>().b << 1.0;
  h.lb.setConstant(-kInf);
  h.ub << 0.6, kInf;
  for (bool warm : {false, true, true}) {
    ASSERT_EQ(h.solve(warm), QpStatus::Optimal);
    EXPECT_NEAR(h.solution()(0), 0.6, 1e-9);
    // level 0 is min 1/2 r^2 + 1/2 eps ||z||^2: r = O(eps) (measured 5e-9 with eps = 1e-8)
    EXPECT_GE(h.solution()(0) + h.solution()(1), 1.0 - 1e-7);
    EXPECT_NEAR(h.level<0>().slack(0), 0.0, 1e-7);
  }
}

namespace {
// WBC-like random HQP, feasible by construction: xi = [accelerations (12), forces (12)], level 0:
// 6 "dynamics" equalities + 12 two-sided "torque" rows around a feasible point, forces in
// [0, fmax] as hard bounds; level 1: 10 task rows of rank 6 (dependent rows, as real task stacks);
// level 2: 22 rows of rank 18 (force tracking + regularisation-like rows).
constexpr int kW = 24;
using Hw = Hqp<kW, Level<6, 12>, Level<10, 0>, Level<22, 0>>;

void randomWbcLike(Hw& h, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  Eigen::VectorXd xf(kW);
  for (int j = 0; j < 12; ++j) xf(j) = 3.0 * u(rng);
  for (int j = 12; j < kW; ++j) xf(j) = pos(rng) < 0.3 ? 0.0 : 100.0 * pos(rng);  // some forces at 0
  auto& L0 = h.level<0>();
  L0.A = Eigen::MatrixXd::NullaryExpr(6, kW, [&] { return u(rng); });
  L0.A.rightCols(12) *= 0.01;  // forces ~100x accelerations: badly scaled columns
  L0.b = L0.A * xf;
  L0.D = Eigen::MatrixXd::NullaryExpr(12, kW, [&] { return 10.0 * u(rng); });
  const Eigen::VectorXd tau = L0.D * xf;
  for (int t = 0; t < 12; ++t) {
    const double w = pos(rng) < 0.3 ? 0.0 : 20.0 * pos(rng);  // some limits active at xf
    L0.lo(t) = tau(t) - w;
    L0.hi(t) = tau(t) + 20.0 * pos(rng);
  }
  auto lowRank = [&](int rows, int rank) {
    const Eigen::MatrixXd U = Eigen::MatrixXd::NullaryExpr(rows, rank, [&] { return u(rng); });
    const Eigen::MatrixXd V = Eigen::MatrixXd::NullaryExpr(rank, kW, [&] { return u(rng); });
    return Eigen::MatrixXd(U * V);
  };
  h.level<1>().A = lowRank(10, 6);
  h.level<1>().b = Eigen::VectorXd::NullaryExpr(10, [&] { return 5.0 * u(rng); });  // conflicting tasks
  h.level<2>().A = lowRank(22, 18);
  h.level<2>().b = Eigen::VectorXd::NullaryExpr(22, [&] { return 50.0 * u(rng); });
  h.lb.head(12).setConstant(-kInf);
  h.ub.head(12).setConstant(kInf);
  h.lb.tail(12).setZero();
  h.ub.tail(12).setConstant(250.0);
}

// Sum over levels of the level objective 1/2||A_i xi - b_i||^2 + 1/2||r_i||^2, per level.
Eigen::Vector3d levelObjectives(const Hw& h) {
  const Eigen::VectorXd x = h.solution();
  Eigen::Vector3d f;
  f(0) = 0.5 * (h.level<0>().A * x - h.level<0>().b).squaredNorm() + 0.5 * h.level<0>().slack.squaredNorm();
  f(1) = 0.5 * (h.level<1>().A * x - h.level<1>().b).squaredNorm();
  f(2) = 0.5 * (h.level<2>().A * x - h.level<2>().b).squaredNorm();
  return f;
}
}  // namespace

// Every level of a feasible-by-construction HQP is solved (no Infeasible / NumericalError at lower
// levels from roundoff), cold and warm along slowly varying sequences, with eps = 1e-8 and 1e-12.
TEST(Hqp, FeasibleByConstructionNeverFails) {
  std::mt19937 rng(spwbc::test::kSeed + 70);
  std::normal_distribution<double> nd(0.0, 1e-2);
  static Hw h;
  int failures = 0, solves = 0;
  spwbc::test::WorstError worst_bound("Hqp bound violation (WBC-like, feasible)");
  for (double eps : {1e-8, 1e-12}) {
    h.settings.regularization = eps;
    for (int seq = 0; seq < 300; ++seq) {
      randomWbcLike(h, rng);
      h.reset();
      for (int step = 0; step < 6; ++step) {
        if (step > 0) {  // neighbouring tick: move the tasks a little (level 0 stays feasible)
          h.level<1>().b += Eigen::VectorXd::NullaryExpr(10, [&] { return nd(rng); });
          h.level<2>().b += Eigen::VectorXd::NullaryExpr(22, [&] { return 10.0 * nd(rng); });
        }
        for (bool warm : {true, false}) {
          const QpStatus st = h.solve(warm);
          ++solves;
          if (st != QpStatus::Optimal) {
            ++failures;
            std::printf("[ failure  ] eps %g seq %d step %d warm %d: %s at level %d\n", eps, seq, step, warm,
                        spwbc::qp::to_string(st), h.failedLevel());
          }
          // the hard bounds hold at the returned point (checked outside the solver; the level-0
          // equalities are least-squares tasks of eq. 11, biased by eps, so not checked here)
          const Eigen::VectorXd x = h.solution();
          worst_bound.add(std::max((h.lb - x).maxCoeff(), (x - h.ub).maxCoeff()));
          EXPECT_LE((h.lb - x).maxCoeff(), 2.5e-8);  // measured 2.3e-9 (bounds of 250)
          EXPECT_LE((x - h.ub).maxCoeff(), 2.5e-8);
        }
      }
    }
  }
  h.settings.regularization = spwbc::qp::HqpSettings{}.regularization;
  std::printf("[ info     ] %d of %d HQP solves not Optimal\n", failures, solves);
  EXPECT_EQ(failures, 0);
}

// eps is a tie-breaker only: with eps = 1e-12 the HQP is solved (rank-deficient tasks handled by
// the QR factor of [A Z; sqrt(eps) I]) and each level's objective matches eps = 1e-8 (the optimal
// values are unique even where the solutions are not). Measured difference ~1e-7 relative (the
// bias of eps = 1e-8 on the residuals); bound 1e-5.
TEST(Hqp, TinyRegularisationGivesSameLevelObjectives) {
  std::mt19937 rng(spwbc::test::kSeed + 71);
  static Hw a, b;
  spwbc::test::WorstError worst("Hqp level objectives eps 1e-12 vs 1e-8 (rel)");
  a.settings.regularization = 1e-8;
  b.settings.regularization = 1e-12;
  for (int trial = 0; trial < 300; ++trial) {
    randomWbcLike(a, rng);
    copyProblem(b, a);
    ASSERT_EQ(a.solve(false), QpStatus::Optimal) << trial;
    ASSERT_EQ(b.solve(false), QpStatus::Optimal) << trial << " level " << b.failedLevel();
    const Eigen::Vector3d fa = levelObjectives(a), fb = levelObjectives(b);
    for (int i = 0; i < 3; ++i) {
      const double e = std::fabs(fa(i) - fb(i)) / std::max(1.0, fa(i));
      worst.add(e);
      EXPECT_LT(e, 1e-5) << "trial " << trial << " level " << i;
    }
  }
}

// Bounded work: a budget per solve and per level ends the solve with MaxIterations (finite
// solution of the levels above) instead of running on.
TEST(Hqp, IterationBudgetGivesMaxIterations) {
  std::mt19937 rng(spwbc::test::kSeed + 72);
  static Hw h;
  randomWbcLike(h, rng);
  ASSERT_EQ(h.solve(false), QpStatus::Optimal);
  const int needed = h.totalIterations();
  ASSERT_GT(needed, 4);
  h.settings.max_total_iterations = needed / 2;
  EXPECT_EQ(h.solve(false), QpStatus::MaxIterations);
  EXPECT_GE(h.failedLevel(), 0);
  EXPECT_LE(h.totalIterations(), needed / 2 + 1);  // the level that hits the budget counts one more
  EXPECT_TRUE(h.solution().allFinite());
  h.settings.max_total_iterations = spwbc::qp::HqpSettings{}.max_total_iterations;
  h.settings.qp.max_iterations = 1;  // per level
  EXPECT_EQ(h.solve(false), QpStatus::MaxIterations);
  EXPECT_EQ(h.failedLevel(), 0);
  h.settings.qp.max_iterations = spwbc::qp::QpSettings{}.max_iterations;
  EXPECT_EQ(h.solve(false), QpStatus::Optimal);
}
}  // namespace test_hqp
