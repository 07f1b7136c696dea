// Centroidal MPC benchmark (centroidal_mpc.hpp): solve time of the condensed QP on the problems
// of a closed-loop run, for horizons N = 10 and N = 5. The problems are recorded first: the
// planner (planner.hpp) drives the nonlinear single rigid body of tests/locomotion/srb_sim.hpp
// at 1 kHz from rest through walk (0.5 m/s) to run (1.6 m/s), solving the MPC at 100 Hz and at
// contact changes; every MPC input is stored. The benchmark then replays them in order, one
// solve (build + QP, with its warm-started second pass) per iteration, and reports the
// per-solve median, p99 and max, and the largest problem size seen.
//
//   ./bench_mpc --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <spwbc/locomotion/planner.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <vector>

#include "../tests/locomotion/srb_sim.hpp"

namespace {

using namespace spwbc;
using namespace spwbc::locomotion;

template <int N>
struct Recording {
  static constexpr int kMax = 1200;
  std::array<MpcInput<N>, kMax> in{};
  SrbModel model;
  int count = 0;
};

/// Closed loop on the nonlinear SRB, recording every MPC input (3 s walk at 0.5 m/s, then 1.6 m/s).
template <int N>
const Recording<N>& recording() {
  static Recording<N> rec;
  if (rec.count > 0) return rec;
  static test::SrbClosedLoop<N> loop;
  loop.start();
  rec.model = loop.planner.mpc.model;
  LocomotionCommand cmd;
  for (int i = 0; i < 7000 && rec.count < Recording<N>::kMax; ++i) {
    cmd.velocity.x() = i < 3000 ? 0.5 : 1.6;
    loop.tick(cmd);
    if (loop.last.solved_this_tick) rec.in[std::size_t(rec.count++)] = loop.planner.mpcInput();
  }
  return rec;
}

template <int N>
void BM_MpcSolve(benchmark::State& state) {
  const Recording<N>& rec = recording<N>();
  static CentroidalMpc<N> mpc;
  mpc.model = rec.model;
  std::vector<double> us;
  us.reserve(100000);
  int i = 0, nv_max = 0, ni_max = 0, failures = 0;
  for (auto _ : state) {
    const MpcInput<N>& in = rec.in[std::size_t(i++ % rec.count)];
    const auto t0 = std::chrono::steady_clock::now();
    const MpcStatus s = mpc.solve(in);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(mpc.wrench(0, 0));
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    failures += s != MpcStatus::Optimal;
    nv_max = std::max(nv_max, mpc.numVariables());
    ni_max = std::max(ni_max, mpc.numInequalities());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["max_us"] = us.back();
  state.counters["problems"] = rec.count;
  state.counters["nv_cap"] = CentroidalMpc<N>::kMaxVariables;
  state.counters["ni_cap"] = CentroidalMpc<N>::kMaxInequalities;
  state.counters["nv_max"] = nv_max;
  state.counters["ni_max"] = ni_max;
  state.counters["failures"] = failures;
}

BENCHMARK_TEMPLATE(BM_MpcSolve, 10)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_MpcSolve, 5)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
