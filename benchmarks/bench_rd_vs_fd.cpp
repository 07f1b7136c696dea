// Table V: RD-WBC vs FD-WBC (and DMC) per contact mode, for every reference robot. Cases
// <robot>/<RD|FD|DMC>/<mode>/<qp|tick> and <robot>/FD/jdt:
//   tick    dynamics + loops + tasks + HQP + torques (the whole controller call), consecutive
//           states of a slow sway/squat: each tick warm-starts from the previous state's solve
//   qp      the HQP solve alone of tick k+1, warm-started from tick k's solve (what a controller
//           pays on consecutive ticks: tick k solved and tick k+1's rows filled untimed)
//   jdt     the Jacobian-derivative term of eq. 6, γ = -J̇_l v (FD only: RD drops eq. 6)
//   worst   only with --worst_ticks=N (not a Google Benchmark flag): N ticks, each timed alone, on
//           random closed states near the stance (actuated joints ±0.15 rad, joint speeds
//           ±0.5 rad/s, base ±0.2 m/s, loops closed by the forward solvers) and N on the sway
//           sequence; counters p50, p99, p999, max [µs] per set, the ticks not Ok and the most
//           HQP active-set changes in one tick (what bounds its work)
//   replay  only with --replay=FILE (a recording of biped_sim --record FILE): every recorded tick
//           in order (each in its recorded mode, warm-started from the previous one as in the
//           simulation), each timed alone; counters n, p50, p99, p999, max [µs], not_ok, degraded
//           and max_iters
//   replay_qp  only with --replay=FILE: the HQP solve alone of every recorded tick (its rows filled
//           untimed by the controller from the recorded state), started from the previous tick's
//           solve (what the controller pays), in three passes over the recording: the hot start
//           (the default), the active-set warm start (HqpSettings::hot_start = false) and cold;
//           counters per phase <phase>[_as|_cold]_p50, _p99, _max [µs] and _iters (mean active-set
//           changes), hot_levels_pct, n and not_optimal; with --dump_hqp=PREFIX every tick's
//           problem is also written to PREFIX_<robot>_<RD|FD>.txt (tools/hqp_replay.hpp); with
//           --replay_passes=1 only the hot-start pass runs (for instruction counts of it alone:
//           valgrind --tool=callgrind, docs/benchmarks.md), 2 adds the active-set warm start
// Then prints Table V per robot (sizes from the problem types, JDT, QP time, RD speed-up) beside
// the paper's figures and writes bench_rd_vs_fd.md / .json in the working directory.
// Run: ./bench_rd_vs_fd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//      ./bench_rd_vs_fd --worst_ticks=100000 --benchmark_filter=worst
//      ./bench_rd_vs_fd --replay=rec.bin --benchmark_filter=replay
//      ./bench_rd_vs_fd --replay=rec.bin --benchmark_filter=replay_qp --dump_hqp=/tmp/walk
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <memory>
#include <string>
#include <vector>

#include "spwbc/robots/biped_stance.hpp"
#include "percentile.hpp"
#include "state_record.hpp"
#include "reference_controllers.hpp"  // the six controllers: extern templates, compiled in examples/reference_controllers
#include "sim_robots.hpp"             // the example's robot table
#include "spwbc/wbc/hold_references.hpp"
#include "hqp_replay.hpp"  // tools/: --dump_hqp

using namespace spwbc;

namespace {
constexpr int kStates = 16;

/// A robot under benchmark: its model, states along a slow sway/squat, references, controllers.
template <class D, class Stack>
struct Bench {
  using Description = D;
  using Tree = typename D::Tree;
  static constexpr int NQ = Tree::NQ, NV = Tree::NV;
  template <wbc::Formulation F>
  using Ctrl = wbc::Wbc<D, F, Stack>;
  Model<Tree> model;
  LoopModel<typename D::Loops> loops;
  wbc::RobotParameters<D> params;
  Data<Tree> data;
  LoopData<typename D::Loops> ld;
  std::vector<Vec<NQ>> q;
  std::vector<Vec<NV>> v;
  std::vector<wbc::References<D>> ref;
  std::unique_ptr<Ctrl<wbc::Formulation::RD>> rd;
  std::unique_ptr<Ctrl<wbc::Formulation::FD>> fd;
  std::unique_ptr<Ctrl<wbc::Formulation::DMC>> dmc;
  Vec<NQ> q_stance;

  /// A random closed state near the stance (the worst-case case; see the file comment).
  void randomState(std::mt19937& rng, Vec<NQ>& qk, Vec<NV>& vk) {
    std::uniform_real_distribution<Scalar> u(-1, 1);
    do {
      qk = q_stance;
      vk.setZero();
      for (int k = 0; k < 6; ++k) vk[k] = 0.2 * u(rng);
      for (int i = 0; i < Tree::NV_ACTUATED; ++i) {
        const int iv = Tree::actuated_v[std::size_t(i)], b = Tree::bodyOfV(iv);
        qk[Tree::idx_q[std::size_t(b)]] += 0.15 * u(rng);
        vk[iv] = 0.5 * u(rng);
      }
    } while (!solveForwardPosition(model, data, loops, ld, qk).ok());
    solveForwardVelocity(model, data, loops, ld, qk, vk);
  }

  template <class Stance>
  Bench(Model<Tree> m, LoopModel<typename D::Loops> l, wbc::RobotParameters<D> p, Stance stance)
      : model(m), loops(l), params(p) {
    Vec<NQ> q0;
    if (!stance(model, loops, q0)) std::fprintf(stderr, "stance failed\n");
    for (int k = 0; k < kStates; ++k) {
      const double t = 2.0 * 3.14159265358979 * k / kStates;
      Vec<NQ> qk = q0;
      qk[2] -= 0.01 * std::sin(t);
      qk[1] += 0.02 * std::sin(t);
      for (int i = 0; i < Tree::NV_ACTUATED; ++i) {
        const int b = Tree::bodyOfV(Tree::actuated_v[std::size_t(i)]);
        qk[Tree::idx_q[std::size_t(b)]] += 0.03 * std::sin(t + i);
      }
      Vec<NV> vk = Vec<NV>::Zero();
      vk[3] = 0.05 * std::cos(t);
      vk[4] = 0.05 * std::cos(t);
      solveForwardPosition(model, data, loops, ld, qk);
      solveForwardVelocity(model, data, loops, ld, qk, vk);
      wbc::References<D> r = wbc::holdReferences<D>(model, data, params, qk);  // frames where they are
      r.frame[0].p = q0.template head<3>();  // the body task pulls towards the stance
      r.frame[0].R.setIdentity();
      r.q = q0;
      q.push_back(qk);
      v.push_back(vk);
      ref.push_back(r);
    }
    q_stance = q0;
    rd = std::make_unique<Ctrl<wbc::Formulation::RD>>(model, loops, params);
    fd = std::make_unique<Ctrl<wbc::Formulation::FD>>(model, loops, params);
    dmc = std::make_unique<Ctrl<wbc::Formulation::DMC>>(model, loops, params);
  }
};

template <class C, class Out, class Refs>
void tickCase(benchmark::State& st, C& c, const std::vector<Vec<C::NQ>>& q, const std::vector<Vec<C::NV>>& v,
              const std::vector<Refs>& ref, int mode) {
  Out out;
  std::size_t k = 0;
  for (auto _ : st) {
    Refs r = ref[k];
    r.mode = mode;
    c.tick(q[k], v[k], r, out);
    benchmark::DoNotOptimize(out.tau.data());
    k = (k + 1) % kStates;
  }
  st.counters["ok"] = out.status == wbc::WbcStatus::Ok;
}

template <int M, class C, class Out, class Refs>
void qpCase(benchmark::State& st, C& c, const std::vector<Vec<C::NQ>>& q, const std::vector<Vec<C::NV>>& v,
            const std::vector<Refs>& ref) {
  Out out;
  auto& pb = c.template problem<M>();
  std::size_t k = 0;
  for (auto _ : st) {
    st.PauseTiming();
    Refs r = ref[k];
    r.mode = M;
    c.tick(q[k], v[k], r, out);  // tick k: its working sets are the warm start of the timed solve
    const std::size_t k1 = (k + 1) % kStates;
    r = ref[k1];
    r.mode = M;
    c.prepare(q[k1], v[k1], r);  // tick k+1's rows
    st.ResumeTiming();
    benchmark::DoNotOptimize(pb.hqp.solve(true));
    k = k1;
  }
  st.counters["nx"] = C::template Problem<M>::NX;
  st.counters["iters"] = pb.hqp.totalIterations();
}

template <class B>
void jdtCase(benchmark::State& st, B& b) {
  auto& c = *b.fd;
  c.computeKinematics(b.q[0], b.v[0]);
  for (auto _ : st) {
    c.computeJdt();
    benchmark::DoNotOptimize(c.kin.gamma.data());
  }
}

long g_worst_ticks = 0;  // --worst_ticks=N

/// Counters <prefix>p50, p99, p999, max of per-tick times [µs].
void percentileCounters(benchmark::State& st, const std::string& prefix, std::vector<double>& us) {
  using examples::percentile;
  st.counters[prefix + "p50"] = percentile(us, 0.5);
  st.counters[prefix + "p99"] = percentile(us, 0.99);
  st.counters[prefix + "p999"] = percentile(us, 0.999);
  st.counters[prefix + "max"] = percentile(us, 1.0);
}

template <class C, class B>
void worstCase(benchmark::State& st, C& c, B& b, int mode) {
  using Clock = std::chrono::steady_clock;
  const std::size_t n = std::size_t(g_worst_ticks);
  std::vector<double> random_us, sway_us;
  random_us.reserve(n);
  sway_us.reserve(n);
  std::mt19937 rng(20261216);
  typename C::Output out;
  long not_ok = 0;
  int max_iterations = 0;  // HQP active-set changes of the tick with the most
  Vec<C::NQ> q;
  Vec<C::NV> v;
  // one tick timed alone; its time into `us`
  auto timedTick = [&](const Vec<C::NQ>& qk, const Vec<C::NV>& vk, std::size_t k, std::vector<double>& us) {
    auto r = b.ref[k % kStates];
    r.mode = mode;
    const auto t0 = Clock::now();
    not_ok += c.tick(qk, vk, r, out) != wbc::WbcStatus::Ok;
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    max_iterations = std::max(max_iterations, out.qp_iterations);
    return us.back();
  };
  for (auto _ : st) {
    double total = 0;
    for (std::size_t k = 0; k < n; ++k) {
      b.randomState(rng, q, v);
      total += timedTick(q, v, k, random_us);
    }
    for (std::size_t k = 0; k < n; ++k) total += timedTick(b.q[k % kStates], b.v[k % kStates], k, sway_us);
    st.SetIterationTime(total * 1e-6 / double(2 * n));  // the mean tick
  }
  percentileCounters(st, "rnd_", random_us);
  percentileCounters(st, "sway_", sway_us);
  st.counters["not_ok"] = double(not_ok);
  st.counters["max_iters"] = double(max_iterations);
}

const char* kModeNames[4] = {"DS", "LS", "RS", "NS"};

std::string g_replay;  // --replay=FILE
bool g_replay_loaded = false;
std::string g_replay_error;  // why the first robot's read failed (the file, or whose it is not)

template <class C, class D>
void replayCase(benchmark::State& st, C& c, const std::vector<examples::RecordedTick<D>>& rec) {
  examples::RecordedWrenchWeight<C> weight(c);
  using Clock = std::chrono::steady_clock;
  std::vector<double> us, us_phase[4];
  us.reserve(rec.size());
  for (auto& u : us_phase) u.reserve(rec.size());
  typename C::Output out;
  long not_ok = 0, degraded = 0;
  int max_iterations = 0;
  for (auto _ : st) {
    double total = 0;
    for (const auto& t : rec) {
      weight.set(t.wrench_weight);
      const auto t0 = Clock::now();
      const wbc::WbcStatus s = c.tick(t.q, t.v, t.ref, out);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      if (t.ref.mode >= 0 && t.ref.mode < 4) us_phase[t.ref.mode].push_back(us.back());
      total += us.back();
      not_ok += s != wbc::WbcStatus::Ok;
      degraded += s == wbc::WbcStatus::Degraded;
      max_iterations = std::max(max_iterations, out.qp_iterations);
    }
    st.SetIterationTime(total * 1e-6 / double(std::max<std::size_t>(rec.size(), 1)));  // the mean tick
  }
  st.counters["n"] = double(rec.size());
  percentileCounters(st, "", us);
  for (int m = 0; m < 4; ++m)  // per contact phase (Table V's rows), medians only
    if (!us_phase[m].empty()) st.counters[std::string(kModeNames[m]) + "_p50"] = examples::percentile(us_phase[m], 0.5);
  st.counters["not_ok"] = double(not_ok);
  st.counters["degraded"] = double(degraded);
  st.counters["max_iters"] = double(max_iterations);
}

std::string g_dump_hqp;  // --dump_hqp=PREFIX
int g_replay_passes = 3;  // --replay_passes=N (1..3): hot start, active-set warm start, cold

template <class C, class D>
void replayQpCase(benchmark::State& st, C& c, const std::vector<examples::RecordedTick<D>>& rec, const std::string& dump) {
  examples::RecordedWrenchWeight<C> weight(c);
  using Clock = std::chrono::steady_clock;
  constexpr int kPasses = 3;  // hot start (the default), active-set warm start, cold
  std::vector<double> us[kPasses][4];
  double iters[kPasses][4] = {};
  long not_optimal = 0, hot_levels = 0, levels = 0;
  std::FILE* f = dump.empty() ? nullptr : std::fopen(dump.c_str(), "w");
  auto setHot = [&](bool on) {
    c.forEachProblem([on](auto& p) { p.hqp.settings.hot_start = on; });
  };
  // one solve of tick t's HQP in its recorded mode, timed; the problem appended to the dump file
  auto solve = [&](const examples::RecordedTick<D>& t, int pass) {
    double time_us = 0;
    staticFor<C::NMODES>([&](auto M) {
      if (t.ref.mode != decltype(M)::value) return;
      auto& h = c.template problem<decltype(M)::value>().hqp;
      const auto t0 = Clock::now();
      const qp::QpStatus s = h.solve(pass < 2);
      time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      not_optimal += s != qp::QpStatus::Optimal;
      iters[pass][M] += h.totalIterations();
      if (pass == 0) {
        hot_levels += h.hotLevels();
        levels += h.kNumLevels;
        if (f) tools::writeReplay(f, h);
      }
    });
    return time_us;
  };
  for (auto _ : st) {
    double total = 0;
    for (int pass = 0; pass < g_replay_passes; ++pass) {
      setHot(pass == 0);
      for (const auto& t : rec) {
        if (t.ref.mode < 0 || t.ref.mode >= C::NMODES) continue;
        weight.set(t.wrench_weight);
        c.prepare(t.q, t.v, t.ref);  // the tick's rows, untimed
        const double time_us = solve(t, pass);
        us[pass][t.ref.mode].push_back(time_us);
        if (pass == 0) total += time_us;
      }
    }
    setHot(true);
    st.SetIterationTime(total * 1e-6 / double(std::max<std::size_t>(rec.size(), 1)));  // the mean hot solve
  }
  if (f) std::fclose(f);
  using examples::percentile;
  st.counters["n"] = double(rec.size());
  st.counters["not_optimal"] = double(not_optimal);
  st.counters["hot_levels_pct"] = 100.0 * double(hot_levels) / double(std::max(levels, 1L));
  const char* pass_names[kPasses] = {"", "_as", "_cold"};
  for (int m = 0; m < C::NMODES && m < 4; ++m) {
    if (us[0][m].empty()) continue;
    const std::string p = kModeNames[m];
    st.counters[p + "_n"] = double(us[0][m].size());
    for (int pass = 0; pass < g_replay_passes; ++pass) {
      const std::string q = p + pass_names[pass];
      st.counters[q + "_p50"] = percentile(us[pass][m], 0.5);
      st.counters[q + "_p99"] = percentile(us[pass][m], 0.99);
      st.counters[q + "_max"] = percentile(us[pass][m], 1.0);
      st.counters[q + "_iters"] = iters[pass][m] / double(us[pass][m].size());
    }
  }
}

// Collects the median of every case for the Table V printout.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_us;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const bool is_median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration;
      if (is_median || (single && !median_us.count(r.run_name.str())))
        median_us[r.run_name.str()] = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMicrosecond ? 1.0 : 1e-3);
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

template <class B>
void registerRobot(const std::string& robot, B& (*get)()) {
  using RdC = typename std::remove_reference_t<decltype(*get().rd)>;
  using FdC = typename std::remove_reference_t<decltype(*get().fd)>;
  using DmcC = typename std::remove_reference_t<decltype(*get().dmc)>;
  using Out = typename RdC::Output;
  using Refs = typename RdC::Refs;
  staticFor<RdC::NMODES>([&](auto M) {
    const std::string mn = kModeNames[M];
    auto reg = [&](const std::string& f, auto ctrl) {
      benchmark::RegisterBenchmark((robot + "/" + f + "/" + mn + "/tick").c_str(), [ctrl, M, get](benchmark::State& st) {
        auto& b = get();
        tickCase<std::remove_reference_t<decltype(*ctrl(b))>, Out, Refs>(st, *ctrl(b), b.q, b.v, b.ref, M);
      })->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark((robot + "/" + f + "/" + mn + "/qp").c_str(), [ctrl, get](benchmark::State& st) {
        auto& b = get();
        qpCase<decltype(M)::value, std::remove_reference_t<decltype(*ctrl(b))>, Out, Refs>(st, *ctrl(b), b.q, b.v, b.ref);
      })->Unit(benchmark::kMicrosecond);
    };
    if (g_worst_ticks > 0) {
      auto worst = [&](const std::string& f, auto ctrl) {
        benchmark::RegisterBenchmark((robot + "/" + f + "/" + mn + "/worst").c_str(), [ctrl, M, get](benchmark::State& st) {
          auto& b = get();
          worstCase(st, *ctrl(b), b, M);
        })->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
      };
      worst("RD", +[](B& b) -> RdC* { return b.rd.get(); });
      worst("FD", +[](B& b) -> FdC* { return b.fd.get(); });
      worst("DMC", +[](B& b) -> DmcC* { return b.dmc.get(); });
    }
    reg("RD", +[](B& b) -> RdC* { return b.rd.get(); });
    reg("FD", +[](B& b) -> FdC* { return b.fd.get(); });
    reg("DMC", +[](B& b) -> DmcC* { return b.dmc.get(); });
  });
  if (!g_replay.empty()) {  // the recording is this robot's, or another's (then nothing is registered)
    using D = typename B::Description;
    static std::vector<examples::RecordedTick<D>> rec;
    std::string error;
    if (!examples::readRecord<D>(g_replay, robot.c_str(), rec, error)) {
      if (g_replay_error.empty()) g_replay_error = error;
    } else {
      std::printf("replay: %zu ticks of %s from %s\n", rec.size(), robot.c_str(), g_replay.c_str());
      g_replay_loaded = true;
      auto replay = [&](const std::string& f, auto ctrl) {
        benchmark::RegisterBenchmark((robot + "/" + f + "/replay").c_str(), [ctrl, get](benchmark::State& st) {
          replayCase(st, *ctrl(get()), rec);
        })->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
      };
      replay("RD", +[](B& b) -> RdC* { return b.rd.get(); });
      replay("FD", +[](B& b) -> FdC* { return b.fd.get(); });
      replay("DMC", +[](B& b) -> DmcC* { return b.dmc.get(); });
      auto replay_qp = [&](const std::string& f, auto ctrl) {
        const std::string dump = g_dump_hqp.empty() ? "" : g_dump_hqp + "_" + robot + "_" + f + ".txt";
        benchmark::RegisterBenchmark((robot + "/" + f + "/replay_qp").c_str(), [ctrl, get, dump](benchmark::State& st) {
          replayQpCase(st, *ctrl(get()), rec, dump);
        })->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
      };
      replay_qp("RD", +[](B& b) -> RdC* { return b.rd.get(); });
      replay_qp("FD", +[](B& b) -> FdC* { return b.fd.get(); });
    }
  }
  benchmark::RegisterBenchmark((robot + "/FD/jdt").c_str(), [get](benchmark::State& st) { jdtCase(st, get()); })
      ->Unit(benchmark::kMicrosecond);
}

template <class B>
void tableRows(const std::string& robot, TableReporter& rep, std::string& md, std::string& js) {
  using RdC = typename std::remove_reference_t<decltype(*std::declval<B&>().rd)>;
  using FdC = typename std::remove_reference_t<decltype(*std::declval<B&>().fd)>;
  // the paper's Table V (i7-1195G7, qpOASES): JDT, FD / RD QP µs, speed-up %
  const double paper[4][4] = {{1.621, 645, 473, 26.66}, {1.423, 490, 376, 23.27}, {1.423, 490, 376, 23.27},
                              {0.977, 225 / (1 - 0.245), 225, 24.50}};
  auto get = [&](const std::string& k) { return rep.median_us.count(k) ? rep.median_us[k] : -1.0; };
  const double jdt = get(robot + "/FD/jdt");
  staticFor<RdC::NMODES>([&](auto M) {
    const std::string p = kModeNames[M], pre = robot + "/";
    const double fq = get(pre + "FD/" + p + "/qp"), rq = get(pre + "RD/" + p + "/qp"), ft = get(pre + "FD/" + p + "/tick"),
                 rt = get(pre + "RD/" + p + "/tick"), dt = get(pre + "DMC/" + p + "/tick");
    const int fd_nq = FdC::template Problem<M>::NX, rd_nq = RdC::template Problem<M>::NX;
    const int fd_nc = FdC::template Problem<M>::N_LOOP_ROWS, rd_nc = RdC::template Problem<M>::N_LOOP_ROWS;
    char line[640];
    std::snprintf(line, sizeof line,
                  "| %s | %s | %d | %d | %d | %d | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f / %.0f | %.2f |\n",
                  robot.c_str(), p.c_str(), fd_nq, fd_nc, rd_nq, rd_nc, jdt, fq, rq, 100 * (fq - rq) / fq, ft, rt,
                  100 * (ft - rt) / ft, dt, paper[M][1], paper[M][2], paper[M][3]);
    md += line;
    std::snprintf(line, sizeof line,
                  "  {\"robot\": \"%s\", \"phase\": \"%s\", \"fd_nq\": %d, \"fd_nc\": %d, \"rd_nq\": %d, \"jdt_us\": %.4f, "
                  "\"fd_qp_us\": %.3f, \"rd_qp_us\": %.3f, \"fd_tick_us\": %.3f, \"rd_tick_us\": %.3f, \"dmc_tick_us\": %.3f},\n",
                  robot.c_str(), p.c_str(), fd_nq, fd_nc, rd_nq, jdt, fq, rq, ft, rt, dt);
    js += line;
  });
}

using BipedBench = Bench<robots::BipedDescription, robots::BipedStack>;
BipedBench& biped() {
  static BipedBench b(robots::makeBipedModel(), robots::makeBipedLoopModel(robots::makeBipedModel()),
                      robots::bipedParameters(), [](const auto& m, const auto& l, auto& q) {
                        return robots::bipedCrouchedConfiguration(m, l, q);
                      });
  return b;
}
using HumanoidBench = Bench<robots::HumanoidDescription, robots::HumanoidStack>;
HumanoidBench& humanoid() {
  static HumanoidBench b(robots::makeHumanoidModel(), robots::makeHumanoidLoopModel(robots::makeHumanoidModel()),
                         robots::humanoidParameters(), [](const auto& m, const auto& l, auto& q) {
                           static robots::HumanoidData data;
                           static robots::HumanoidLoopData ld;
                           return robots::humanoidStandingConfiguration(m, l, data, ld, q).ok();
                         });
  return b;
}
}  // namespace

int main(int argc, char** argv) {
  // --worst_ticks=N, --replay=FILE, --dump_hqp=PREFIX and --replay_passes=N: ours, removed before
  // Google Benchmark parses the rest
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--worst_ticks=", 0) == 0) g_worst_ticks = std::atol(a.c_str() + 14);
    else if (a.rfind("--replay=", 0) == 0) g_replay = a.substr(9);
    else if (a.rfind("--dump_hqp=", 0) == 0) g_dump_hqp = a.substr(11);
    else if (a.rfind("--replay_passes=", 0) == 0) g_replay_passes = std::clamp(std::atoi(a.c_str() + 16), 1, 3);
    else continue;
    for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
    --argc;
    --i;
  }
  benchmark::Initialize(&argc, argv);
  registerRobot<BipedBench>("biped", biped);
  registerRobot<HumanoidBench>("humanoid", humanoid);
  if (!g_replay.empty() && !g_replay_loaded) {
    std::fprintf(stderr, "--replay: %s (a recording of a reference robot comes from biped_sim --record)\n",
                 g_replay_error.c_str());
    return 2;
  }
  TableReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);

  std::string md = "| robot | CP | FD n_q | FD n_c | RD n_q | RD n_c | JDT µs | FD QP µs | RD QP µs | QP speed-up % | FD tick µs | "
                   "RD tick µs | tick speed-up % | DMC tick µs | paper FD / RD QP µs | paper speed-up % |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string js = "[\n";
  tableRows<BipedBench>("biped", rep, md, js);
  tableRows<HumanoidBench>("humanoid", rep, md, js);
  if (js.size() > 2) js.erase(js.size() - 2, 1);  // the last comma
  js += "]\n";
  std::printf("\nTable V (medians; paper: i7-1195G7, qpOASES, JDT %.3f/%.3f/%.3f µs for DS/LS/NS)\n%s", 1.621, 1.423,
              0.977, md.c_str());
  if (FILE* f = std::fopen("bench_rd_vs_fd.md", "w")) { std::fputs(md.c_str(), f); std::fclose(f); }
  if (FILE* f = std::fopen("bench_rd_vs_fd.json", "w")) { std::fputs(js.c_str(), f); std::fclose(f); }
  benchmark::Shutdown();
  return 0;
}
