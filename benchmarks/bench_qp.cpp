// QP layer benchmark: single dense QPs and 3-level HQPs (eq. 11) at the paper's sizes, cold vs
// warm start, fixed-size vs Eigen::MatrixXd storage, all in one run. Problems are WBC-like:
// xi = [vdot, lambda_l (12), lambda_c (32)], level 0 = floating-base EoM (6) + contact (12)
// [+ loop acceleration (12), FD only] equality rows, 24 two-sided torque-limit rows, hard bounds
// 0 <= lambda_c <= 250; level 1 = body motion + passive-joint torque (10 rows); level 2 =
// contact-force tracking (32) + loop-force minimisation (12). Random but structured, feasible,
// with some torque limits and many force bounds active; a slowly varying sequence of 32 ticks
// is replayed so that warm starts see realistic small changes.
//
//   ./bench_qp --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <spwbc/qp/dense_qp.hpp>
#include <spwbc/qp/hqp.hpp>

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <vector>

namespace {

using spwbc::qp::kInf;
using spwbc::qp::Level;
using spwbc::qp::QpStatus;

constexpr int kTicks = 32;

template <int NV>
struct WbcProblem {
  static constexpr int kNc = 32, kNl = 12, kNa = NV - kNc - kNl;  // vdot size
  static constexpr int kEq0 = NV == 78 ? 30 : 18;
  Eigen::MatrixXd A0, D0, A1, A2;
  Eigen::VectorXd b0, lo0, hi0, b1, b2, lb, ub;
};

// One tick of a slowly varying WBC-like problem (phase in [0, 1]).
template <int NV>
WbcProblem<NV> makeProblem(unsigned seed, double phase) {
  using P = WbcProblem<NV>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  auto rnd = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng); })); };
  P p;
  const double w = 0.05 * std::sin(6.28 * phase);
  // feasible reference point: accelerations, loop forces, friction coefficients (some zero)
  Eigen::VectorXd xf(NV);
  xf.head(P::kNa) = 2.0 * rnd(P::kNa, 1);
  xf.segment(P::kNa, P::kNl) = 50.0 * rnd(P::kNl, 1);
  for (int i = 0; i < P::kNc; ++i) xf(P::kNa + P::kNl + i) = pos(rng) < 0.3 ? 0.0 : 60.0 * pos(rng);
  // level 0: EoM rows couple everything, contact / loop rows act on vdot only
  p.A0 = Eigen::MatrixXd::Zero(P::kEq0, NV);
  p.A0.topRows(6) = rnd(6, NV);
  p.A0.topRows(6).rightCols(P::kNc + P::kNl) *= 0.05;  // forces are ~50x larger than accelerations
  p.A0.bottomRows(P::kEq0 - 6).leftCols(P::kNa) = rnd(P::kEq0 - 6, P::kNa);
  p.A0 += w * rnd(P::kEq0, NV).cwiseProduct((p.A0.array() != 0.0).matrix().template cast<double>());
  p.b0 = p.A0 * xf;
  // torque-limit rows: tau_a = Pi_a (H vdot + C + g - J^T lambda)
  p.D0 = rnd(24, NV);
  p.D0.rightCols(P::kNc + P::kNl) *= 0.05;
  const Eigen::VectorXd tf = p.D0 * xf;
  p.lo0.resize(24);
  p.hi0.resize(24);
  for (int i = 0; i < 24; ++i) {
    p.lo0(i) = tf(i) - (i % 5 == 0 ? 0.05 : 2.0 + pos(rng));
    p.hi0(i) = tf(i) + (i % 7 == 1 ? 0.05 : 2.0 + pos(rng));
  }
  p.lb = Eigen::VectorXd::Constant(NV, -kInf);
  p.ub = Eigen::VectorXd::Constant(NV, kInf);
  p.lb.tail(P::kNc).setZero();
  p.ub.tail(P::kNc).setConstant(250.0);
  // level 1: body motion (6) + passive-joint torque (4) rows
  p.A1 = rnd(10, NV);
  p.A1.topRows(6).rightCols(P::kNc + P::kNl).setZero();
  p.A1.bottomRows(4).rightCols(P::kNc + P::kNl) *= 0.05;
  p.b1 = p.A1 * xf + (0.5 + w) * rnd(10, 1);
  // level 2: contact-force tracking (32) + loop-force minimisation (12), weighted 0.1
  p.A2 = Eigen::MatrixXd::Zero(44, NV);
  p.A2.block(0, P::kNa + P::kNl, P::kNc, P::kNc).setIdentity();
  p.A2.block(P::kNc, P::kNa, P::kNl, P::kNl).setIdentity();
  p.A2 *= 0.1;
  p.b2 = Eigen::VectorXd::Zero(44);
  p.b2.head(P::kNc) = 0.1 * (40.0 * Eigen::VectorXd::Ones(P::kNc) + 10.0 * rnd(P::kNc, 1));
  return p;
}

template <int NV>
const std::vector<WbcProblem<NV>>& sequence() {
  static const std::vector<WbcProblem<NV>> seq = [] {
    std::vector<WbcProblem<NV>> s;
    for (int t = 0; t < kTicks; ++t) s.push_back(makeProblem<NV>(1234u, t / double(kTicks)));
    return s;
  }();
  return seq;
}

// ---- single QP: weighted form of the same problem (equalities of level 0 hard)
template <int NV>
using SingleQp = spwbc::qp::DenseQp<NV, WbcProblem<NV>::kEq0, 24>;
template <int NV>
using SingleQpDyn = spwbc::qp::DenseQp<NV, WbcProblem<NV>::kEq0, 24, true>;

template <class QP, int NV>
void fillQp(QP& qp, const WbcProblem<NV>& p) {
  qp.H.noalias() = p.A1.transpose() * p.A1;
  qp.H.noalias() += p.A2.transpose() * p.A2;
  qp.H.diagonal().array() += 1e-4;
  qp.g.noalias() = -p.A1.transpose() * p.b1;
  qp.g.noalias() -= p.A2.transpose() * p.b2;
  qp.A = p.A0;
  qp.b = p.b0;
  qp.C = p.D0;
  qp.lo = p.lo0;
  qp.hi = p.hi0;
  qp.lb = p.lb;
  qp.ub = p.ub;
}

template <class QP, int NV>
void benchQp(benchmark::State& state, bool warm) {
  static auto qp = std::make_unique<QP>();
  const auto& seq = sequence<NV>();
  int t = 0;
  double iters = 0;
  long n = 0;
  for (auto _ : state) {
    fillQp(*qp, seq[static_cast<size_t>(t)]);
    const QpStatus s = warm ? qp->solve(qp->workingSet()) : qp->solve();
    if (s != QpStatus::Optimal) state.SkipWithError(spwbc::qp::to_string(s));
    iters += qp->iterations();
    ++n;
    benchmark::DoNotOptimize(qp->x().data());
    t = (t + 1) % kTicks;
  }
  state.counters["active_set_changes"] = iters / double(n);
  state.counters["active"] = qp->activeSetSize();
}

// ---- 3-level HQP
template <int NV, bool Dyn>
using Hqp3 = spwbc::qp::HqpT<NV, Dyn, Level<WbcProblem<NV>::kEq0, 24>, Level<10, 0>, Level<44, 0>>;

template <class H, int NV>
void fillHqp(H& h, const WbcProblem<NV>& p) {
  h.template level<0>().A = p.A0;
  h.template level<0>().b = p.b0;
  h.template level<0>().D = p.D0;
  h.template level<0>().lo = p.lo0;
  h.template level<0>().hi = p.hi0;
  h.template level<1>().A = p.A1;
  h.template level<1>().b = p.b1;
  h.template level<2>().A = p.A2;
  h.template level<2>().b = p.b2;
  h.lb = p.lb;
  h.ub = p.ub;
}

template <int NV, bool Dyn>
void benchHqp(benchmark::State& state, bool warm) {
  static auto h = std::make_unique<Hqp3<NV, Dyn>>();
  const auto& seq = sequence<NV>();
  int t = 0;
  double iters = 0;
  long n = 0;
  for (auto _ : state) {
    fillHqp(*h, seq[static_cast<size_t>(t)]);
    const QpStatus s = h->solve(warm);
    if (s != QpStatus::Optimal) state.SkipWithError(spwbc::qp::to_string(s));
    iters += h->totalIterations();
    ++n;
    benchmark::DoNotOptimize(h->solution().data());
    t = (t + 1) % kTicks;
  }
  state.counters["active_set_changes"] = iters / double(n);
  state.counters["level0_vars"] = h->template level<0>().num_variables;
  state.counters["level2_vars"] = h->template level<2>().num_variables;
}

// Registration (static initialiser; same order as the table in docs/qp.md).
const bool kRegistered = [] {
  benchmark::RegisterBenchmark("qp/cold/62", [](benchmark::State& s) { benchQp<SingleQp<62>, 62>(s, false); });
  benchmark::RegisterBenchmark("qp/warm/62", [](benchmark::State& s) { benchQp<SingleQp<62>, 62>(s, true); });
  benchmark::RegisterBenchmark("qp/cold/62/dynamic", [](benchmark::State& s) { benchQp<SingleQpDyn<62>, 62>(s, false); });
  benchmark::RegisterBenchmark("qp/warm/62/dynamic", [](benchmark::State& s) { benchQp<SingleQpDyn<62>, 62>(s, true); });
  benchmark::RegisterBenchmark("qp/cold/78", [](benchmark::State& s) { benchQp<SingleQp<78>, 78>(s, false); });
  benchmark::RegisterBenchmark("qp/warm/78", [](benchmark::State& s) { benchQp<SingleQp<78>, 78>(s, true); });
  benchmark::RegisterBenchmark("hqp3/cold/62", [](benchmark::State& s) { benchHqp<62, false>(s, false); });
  benchmark::RegisterBenchmark("hqp3/warm/62", [](benchmark::State& s) { benchHqp<62, false>(s, true); });
  benchmark::RegisterBenchmark("hqp3/cold/62/dynamic", [](benchmark::State& s) { benchHqp<62, true>(s, false); });
  benchmark::RegisterBenchmark("hqp3/warm/62/dynamic", [](benchmark::State& s) { benchHqp<62, true>(s, true); });
  benchmark::RegisterBenchmark("hqp3/cold/78", [](benchmark::State& s) { benchHqp<78, false>(s, false); });
  benchmark::RegisterBenchmark("hqp3/warm/78", [](benchmark::State& s) { benchHqp<78, false>(s, true); });
  benchmark::RegisterBenchmark("hqp3/warm/78/dynamic", [](benchmark::State& s) { benchHqp<78, true>(s, true); });
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
