// Status fuzz of DenseQp: random problems of every Hessian kind the whole-body controller (and
// worse) produces, feasible or infeasible by construction, solved cold and warm (own, neighbour's
// and random working sets). A status is wrong when
//   * Optimal, but the scaled KKT ratios of kkt_check.hpp (computed from the data, outside the
//     solver) exceed QpSettings::kkt_tol;
//   * Infeasible on a problem feasible by construction;
//   * Optimal on a problem infeasible by construction.
// Other statuses (NumericalError, MaxIterations) are honest failures: counted and bounded.
// Problems: SPWBC_QP_FUZZ_PROBLEMS (default 20000, a few seconds); long local run:
//   SPWBC_QP_FUZZ_PROBLEMS=1000000 ./build/tests/qp/test_qp_fuzz
// Problem k uses the seed kSeed + k, so a reported index reproduces alone (SPWBC_QP_FUZZ_FIRST=k,
// SPWBC_QP_FUZZ_PROBLEMS=1; SPWBC_QP_FUZZ_TRACE=1 prints the final active set of honest failures).
#include <spwbc/qp/dense_qp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "kkt_check.hpp"
#include "test_utils.hpp"

// The file's own scope: the QP tests share one unity-built translation unit (tests/CMakeLists.txt).
namespace test_qp_fuzz {

using spwbc::qp::DenseQp;
using spwbc::qp::kInf;
using spwbc::qp::QpStatus;
using spwbc::qp::Side;

namespace {

constexpr int kN = 12, kE = 4, kI = 12;
using Qp = DenseQp<kN, kE, kI>;

enum HessianKind { kWell, kIll, kLowRank, kLeastSquares, kLeastSquaresFactor, kBadlyScaled, kNumKinds };
const char* kKindName[kNumKinds] = {"well-conditioned", "ill-conditioned 1e-6..1e2", "low-rank + 1e-8 I",
                                    "M'M + 1e-8 I", "M'M + 1e-8 I (QR factor)", "badly scaled"};

long envLong(const char* name, long def) {
  const char* v = std::getenv(name);
  return v ? std::atol(v) : def;
}

struct Problem {
  int n = 0, ne = 0, ni = 0;
  bool feasible = true;
  HessianKind kind = kWell;
  Eigen::MatrixXd M;  // least-squares factor (kinds kLeastSquares*)
  Eigen::VectorXd v;
};

Eigen::MatrixXd randomOrthogonal(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  const Eigen::MatrixXd G = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return nd(rng); });
  return Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
}

// Fills qp with a random problem of the given kind; feasible problems contain a known point xf.
Problem randomProblem(Qp& qp, std::mt19937_64& rng, HessianKind kind, bool feasible) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  std::normal_distribution<double> nd;
  Problem pb;
  pb.kind = kind;
  pb.feasible = feasible;
  const int n = std::uniform_int_distribution<int>(2, kN)(rng);
  int ne = std::uniform_int_distribution<int>(0, std::min(kE, n - 1))(rng);
  int ni = std::uniform_int_distribution<int>(0, kI)(rng);
  pb.n = n;
  pb.ne = ne;
  pb.ni = ni;
  qp.setDimensions(n, ne, ni);
  qp.settings = spwbc::qp::QpSettings{};
  // Hessian and gradient
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd g = 5.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  Eigen::VectorXd colscale = Eigen::VectorXd::Ones(n);
  switch (kind) {
    case kWell: {
      const Eigen::MatrixXd Q = randomOrthogonal(n, rng);
      const Eigen::VectorXd ev = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.1 + 9.9 * pos(rng); });
      H = Q * ev.asDiagonal() * Q.transpose();
      break;
    }
    case kIll: {
      const Eigen::MatrixXd Q = randomOrthogonal(n, rng);
      const Eigen::VectorXd ev = Eigen::VectorXd::NullaryExpr(n, [&] { return std::pow(10.0, -6.0 + 8.0 * pos(rng)); });
      H = Q * ev.asDiagonal() * Q.transpose();
      break;
    }
    case kLowRank: {  // rank r < n; g has a component outside the range (minimiser ~1e8 away)
      const int r = std::uniform_int_distribution<int>(0, n - 1)(rng);
      const Eigen::MatrixXd V = Eigen::MatrixXd::NullaryExpr(n, std::max(r, 1), [&] { return u(rng); });
      H = (r > 0 ? Eigen::MatrixXd(V * V.transpose()) : Eigen::MatrixXd::Zero(n, n)) +
          1e-8 * Eigen::MatrixXd::Identity(n, n);
      break;
    }
    case kLeastSquares:
    case kLeastSquaresFactor: {  // eq. 11's form: M'M + 1e-8 I, g = -M'v, M wide or rank-deficient
      const int m = std::uniform_int_distribution<int>(1, n + 2)(rng);
      pb.M = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return u(rng); });
      if (m > 1 && pos(rng) < 0.5) pb.M.row(m - 1) = -2.0 * pb.M.row(0);  // dependent task rows
      pb.v = 3.0 * Eigen::VectorXd::NullaryExpr(m, [&] { return u(rng); });
      H = pb.M.transpose() * pb.M + 1e-8 * Eigen::MatrixXd::Identity(n, n);
      g = -pb.M.transpose() * pb.v;
      break;
    }
    case kBadlyScaled: {
      const Eigen::MatrixXd Q = randomOrthogonal(n, rng);
      const Eigen::VectorXd ev = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.1 + 9.9 * pos(rng); });
      colscale = Eigen::VectorXd::NullaryExpr(n, [&] { return std::pow(10.0, -2.0 + 4.0 * pos(rng)); });
      H = colscale.asDiagonal() * Q * ev.asDiagonal() * Q.transpose() * colscale.asDiagonal();
      g = colscale.asDiagonal() * g;
      break;
    }
    default: break;
  }
  qp.H.topLeftCorner(n, n) = 0.5 * (H + H.transpose());
  qp.g.head(n) = g;
  // Constraints around a known point xf (in the variables' own scale)
  const Eigen::VectorXd xf = colscale.cwiseInverse().asDiagonal() * Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  auto rowScale = [&] { return kind == kBadlyScaled ? std::pow(10.0, -3.0 + 6.0 * pos(rng)) : 1.0; };
  for (int i = 0; i < ne; ++i) {
    qp.A.row(i).head(n) = rowScale() * Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
    if (i > 0 && pos(rng) < 0.2) qp.A.row(i).head(n) = 2.0 * qp.A.row(i - 1).head(n);  // redundant
    if (pos(rng) < 0.05) qp.A.row(i).head(n).setZero();                               // padding
    qp.b(i) = qp.A.row(i).head(n).dot(xf);
  }
  for (int i = 0; i < ni; ++i) {
    qp.C.row(i).head(n) = rowScale() * Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
    const double dup = pos(rng);
    if (i > 0 && dup < 0.15) qp.C.row(i).head(n) = qp.C.row(i - 1).head(n);                 // duplicated
    else if (i > 0 && dup < 0.25) qp.C.row(i).head(n) = -3.0 * qp.C.row(i - 1).head(n);     // opposite
    else if (i > 1 && dup < 0.32)                                                            // combination
      qp.C.row(i).head(n) = qp.C.row(i - 1).head(n) + 0.5 * qp.C.row(i - 2).head(n);
    if (pos(rng) < 0.05) qp.C.row(i).head(n).setZero();                                      // padding
    const double val = qp.C.row(i).head(n).dot(xf);
    const double w = std::max(1e-3, qp.C.row(i).head(n).norm());
    const double r = pos(rng);
    qp.lo(i) = r < 0.2 ? -kInf : val - (r < 0.6 ? 0.0 : w * pos(rng));  // many tight at xf
    qp.hi(i) = r > 0.8 ? kInf : val + (r > 0.5 ? 0.0 : w * pos(rng));
    if (pos(rng) < 0.05) qp.lo(i) = qp.hi(i) = val;  // two-sided equality row
  }
  for (int j = 0; j < n; ++j) {
    const double r = pos(rng), s = 1.0 / colscale(j);
    qp.lb(j) = r < 0.3 ? -kInf : xf(j) - (r < 0.45 ? 0.0 : s * pos(rng));
    qp.ub(j) = r > 0.7 ? kInf : xf(j) + (r > 0.55 ? 0.0 : s * pos(rng));
  }
  if (!feasible) {  // three constructions, each with a margin of 0.1 .. 1 (relative)
    const int how = std::uniform_int_distribution<int>(0, 2)(rng);
    const double margin = 0.1 + 0.9 * pos(rng);
    if (how == 0 || ni < 2) {  // a row above its maximum over the bound box
      for (int j = 0; j < n; ++j) {
        qp.lb(j) = xf(j) - 1.0 / colscale(j);
        qp.ub(j) = xf(j) + 1.0 / colscale(j);
      }
      if (ni == 0) {
        pb.ni = ni = 1;
        qp.setDimensions(n, ne, ni);
      }
      qp.C.row(0).head(n) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return u(rng); });
      double mx = 0.0;
      for (int j = 0; j < n; ++j) mx += std::max(qp.C(0, j) * qp.lb(j), qp.C(0, j) * qp.ub(j));
      qp.lo(0) = mx + margin * std::max(1.0, std::fabs(mx));
      qp.hi(0) = kInf;
    } else if (how == 1) {  // two rows with the same normal and disjoint intervals
      if (qp.C.row(0).head(n).norm() == 0.0) qp.C.row(0).head(n).setOnes();
      const double f = pos(rng) < 0.5 ? 1.0 : 2.0;
      qp.C.row(1).head(n) = f * qp.C.row(0).head(n);
      const double w = std::max(1.0, qp.C.row(0).head(n).norm());
      qp.lo(0) = w;
      qp.hi(0) = kInf;
      qp.lo(1) = -kInf;
      qp.hi(1) = f * (1.0 - margin) * w;
    } else {  // equality rows against the bounds: sum x = n + margin with 0 <= x <= 1 (scaled)
      if (ne == 0) {
        pb.ne = ne = 1;
        qp.setDimensions(n, ne, ni);
      }
      for (int j = 0; j < n; ++j) {
        qp.lb(j) = 0.0;
        qp.ub(j) = 1.0 / colscale(j);
      }
      qp.A.row(0).head(n) = colscale.transpose();
      qp.b(0) = n + margin * n;
    }
  }
  return pb;
}

spwbc::test::ScaledKkt check(const Qp& qp, const Problem& pb) {
  const int n = pb.n, ne = pb.ne, ni = pb.ni;
  Eigen::MatrixXd H = qp.H.topLeftCorner(n, n);
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose().triangularView<Eigen::StrictlyUpper>();
  return spwbc::test::scaledKkt(H, qp.g.head(n), qp.A.topLeftCorner(ne, n), qp.b.head(ne), qp.C.topLeftCorner(ni, n),
                                qp.lo.head(ni), qp.hi.head(ni), qp.lb.head(n), qp.ub.head(n), qp.x().head(n),
                                qp.y().head(ne), qp.lambda().head(ni), qp.mu().head(n), qp.settings.kkt_tol);
}

struct Counts {
  long solves = 0, optimal = 0, wrong = 0, honest = 0, infeasible_found = 0, infeasible_problems = 0;
  long by_kind_solves[kNumKinds] = {}, by_kind_honest[kNumKinds] = {}, by_kind_wrong[kNumKinds] = {};
  double worst_kkt = 0.0;
};

// Solves once (cold or from ws) and classifies the status.
void solveAndClassify(Qp& qp, const Problem& pb, const Qp::WorkingSetType* ws, Counts& c, long index,
                      const char* how) {
  if (pb.kind == kLeastSquaresFactor) qp.setLeastSquares(pb.M, pb.v, 1e-8);
  const QpStatus st = ws ? qp.solve(*ws) : qp.solve();
  ++c.solves;
  ++c.by_kind_solves[pb.kind];
  bool wrong = false;
  EXPECT_TRUE(qp.x().head(pb.n).allFinite()) << "problem " << index << " " << how;
  if (st == QpStatus::Optimal) {
    ++c.optimal;
    const auto r = check(qp, pb);
    if (pb.feasible) c.worst_kkt = std::max(c.worst_kkt, r.worst());
    wrong = !pb.feasible || !(r.worst() <= qp.settings.kkt_tol);
    if (wrong && c.wrong < 10) {
      std::printf("[ wrong    ] problem %ld (%s, %s): Optimal, primal %.2e stat %.2e dual %.2e%s\n", index,
                  kKindName[pb.kind], how, r.primal, r.stationarity, r.dual, pb.feasible ? "" : " (infeasible)");
    }
  } else if (st == QpStatus::Infeasible) {
    c.infeasible_found += !pb.feasible;
    wrong = pb.feasible;
    if (wrong && c.wrong < 10) {
      std::printf("[ wrong    ] problem %ld (%s, %s): Infeasible on a feasible problem\n", index,
                  kKindName[pb.kind], how);
    }
  } else {
    ++c.honest;
    ++c.by_kind_honest[pb.kind];
    if (c.honest < 5) {
      std::printf("[ honest   ] problem %ld (%s, %s): %s after %d iterations, %d passes (KKT ratios %.1e %.1e %.1e)\n",
                  index, kKindName[pb.kind], how, spwbc::qp::to_string(st), qp.iterations(), qp.passes(),
                  qp.kktPrimal(), qp.kktStationarity(), qp.kktDualSign());
    if (std::getenv("SPWBC_QP_FUZZ_TRACE")) {
      const auto& kc = qp.kernel();
      std::printf("n %d ne %d ni %d q %d neq_act %d |x| %.3e\n", pb.n, pb.ne, pb.ni, kc.q_, kc.num_eq_active_, qp.x().head(pb.n).norm());
      for (int k = 0; k < kc.q_; ++k) std::printf("  act %d side %d u %.3e\n", kc.act[k], (int)kc.side[k], kc.u[k]);
      for (int i = 0; i < pb.ni; ++i) std::printf("  row %d: %.6e in [%.6e, %.6e] ws %d skip %d tmp %d nrm %.2e\n", i, qp.C.row(i).head(pb.n).dot(qp.x().head(pb.n)), qp.lo(i), qp.hi(i), (int)qp.workingSet().ineq[i], kc.skip[i], kc.tmp_skip[i], kc.rownorm[i]);
      for (int j = 0; j < pb.n; ++j) std::printf("  x %d: %.6e in [%.6e, %.6e] ws %d skip %d\n", j, qp.x()(j), qp.lb(j), qp.ub(j), (int)qp.workingSet().bound[j], kc.bound_skip[j]);
    }
    }
  }
  if (wrong) {
    ++c.wrong;
    ++c.by_kind_wrong[pb.kind];
  }
}

}  // namespace

TEST(DenseQpFuzz, StatusNeverLies) {
  static Qp qp;
  const long problems = envLong("SPWBC_QP_FUZZ_PROBLEMS", 20000);
  const long first = envLong("SPWBC_QP_FUZZ_FIRST", 0);
  Counts c;
  Qp::WorkingSetType neighbour_ws;
  neighbour_ws.clear();
  for (long k = first; k < first + problems; ++k) {
    std::mt19937_64 rng(spwbc::test::kSeed + static_cast<unsigned long>(k));
    const auto kind = static_cast<HessianKind>(k % kNumKinds);
    const bool feasible = (k / kNumKinds) % 10 != 9;  // 10 % infeasible by construction
    const Problem pb = randomProblem(qp, rng, kind, feasible);
    c.infeasible_problems += !feasible;
    solveAndClassify(qp, pb, nullptr, c, k, "cold");
    const Qp::WorkingSetType own = qp.workingSet();
    solveAndClassify(qp, pb, &own, c, k, "warm own");
    solveAndClassify(qp, pb, &neighbour_ws, c, k, "warm neighbour");
    Qp::WorkingSetType rnd;
    for (auto& s : rnd.ineq) s = static_cast<Side>(static_cast<int>(rng() % 3) - 1);
    for (auto& s : rnd.bound) s = static_cast<Side>(static_cast<int>(rng() % 3) - 1);
    solveAndClassify(qp, pb, &rnd, c, k, "warm random");
    neighbour_ws = own;
  }
  std::printf("[ info     ] %ld problems, %ld solves: %ld Optimal, %ld wrong statuses, %ld honest failures, "
              "%ld of %ld infeasible-by-construction solves reported Infeasible\n",
              problems, c.solves, c.optimal, c.wrong, c.honest, c.infeasible_found, 4 * c.infeasible_problems);
  for (int k = 0; k < kNumKinds; ++k) {
    std::printf("[ info     ]   %-28s solves %8ld  honest failures %6ld  wrong %ld\n", kKindName[k],
                c.by_kind_solves[k], c.by_kind_honest[k], c.by_kind_wrong[k]);
  }
  std::printf("[ worst    ] scaled KKT ratio of Optimal feasible solves     %.3e (tolerance %.0e)\n", c.worst_kkt,
              qp.settings.kkt_tol);
  EXPECT_EQ(c.wrong, 0);
  // Honest failures (NumericalError / MaxIterations / NotConvex): measured 0 in 20000 problems (see
  // docs/qp.md); allowed up to 1 in 1000 solves so a change in rounding does not flip the test.
  EXPECT_LE(c.honest, c.solves / 1000);
  // Infeasible-by-construction problems must be found infeasible (not just "not Optimal"), measured
  // every one of them.
  EXPECT_GE(c.infeasible_found, 4 * c.infeasible_problems - 4 * c.infeasible_problems / 1000);
}
}  // namespace test_qp_fuzz
