// Table V: RD-WBC vs FD-WBC (and DMC) per contact phase. Cases <RD|FD|DMC>/<DS|LS|RS|NS>/<qp|jdt|tick>:
//   qp   the HQP solve of eq. 11 (task rows of the state already filled), warm-started
//   jdt  the Jacobian-derivative term of eq. 6, γ = -J̇_l v (FD only: RD drops eq. 6)
//   tick dynamics + loops + tasks + HQP + torques (the whole controller call)
// Then prints Table V (sizes, JDT, QP time, RD speed-up) beside the paper's figures and writes it
// to bench_rd_vs_fd.md and bench_rd_vs_fd.json in the working directory.
// Run: ./bench_rd_vs_fd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "spwbc/robots/biped_wbc.hpp"

using namespace spwbc;
using namespace spwbc::robots;
using wbc::ContactPhase;

namespace {
constexpr int kStates = 16;
struct World {
  BipedModel model = makeBipedModel();
  BipedLoopModel loops = makeBipedLoopModel(model);
  BipedData data;
  BipedLoopData ld;
  std::vector<Vec<39>> q;
  std::vector<Vec<34>> v;
  std::vector<WbcReferences> ref;
  World() {
    // a slow sway and squat around the stance, loops closed by the forward solvers
    for (int k = 0; k < kStates; ++k) {
      const double t = 2.0 * 3.14159265358979 * k / kStates;
      Vec<39> qk = bipedStandingConfiguration();
      qk[2] -= 0.03 + 0.02 * std::sin(t);
      qk[1] += 0.02 * std::sin(t);
      for (int s = 0; s < 2; ++s) {
        const int o = 7 + 16 * s;
        qk[o + 2] = -0.3 - 0.05 * std::sin(t);  // hip pitch
        qk[o + 3] = 0.6 + 0.1 * std::sin(t);    // knee
      }
      Vec<34> vk = Vec<34>::Zero();
      vk[3] = 0.05 * std::cos(t);
      vk[4] = 0.05 * std::cos(t);
      solveForwardPosition(model, data, loops, ld, qk);
      solveForwardVelocity(model, data, loops, ld, qk, vk);
      WbcReferences r;
      r.body.p = qk.head<3>();
      r.body.p[1] = 0.0;
      for (int s = 0; s < 2; ++s) r.wrench[s] << 0, 0, 0, 0, 0, 0.5 * 60 * 9.81;
      q.push_back(qk);
      v.push_back(vk);
      ref.push_back(r);
    }
  }
};
World& W() {
  static World w;
  return w;
}
BipedRdWbc& RD() {
  static BipedRdWbc c(W().model, W().loops);
  return c;
}
BipedFdWbc& FD() {
  static BipedFdWbc c(W().model, W().loops);
  return c;
}
BipedDmc& DMC() {
  static BipedDmc c(W().model);
  return c;
}

template <class Ctrl>
void tickCase(benchmark::State& st, Ctrl& c, ContactPhase ph) {
  auto& w = W();
  WbcOutput out;
  std::size_t k = 0;
  for (auto _ : st) {
    WbcReferences r = w.ref[k];
    r.phase = ph;
    c.tick(w.q[k], w.v[k], r, out);
    benchmark::DoNotOptimize(out.tau.data());
    k = (k + 1) % kStates;
  }
  st.counters["ok"] = out.status == wbc::WbcStatus::Ok;
}

template <class Ctrl, class Pb>
void qpCase(benchmark::State& st, Ctrl& c, Pb& pb, ContactPhase ph) {
  auto& w = W();
  WbcOutput out;
  // fill the problem rows once per state, then time the solves over the cycle of states
  std::vector<typename Pb::Hqp*> dummy;
  std::size_t k = 0;
  for (auto _ : st) {
    st.PauseTiming();
    WbcReferences r = w.ref[k];
    r.phase = ph;
    c.tick(w.q[k], w.v[k], r, out);  // fills and solves; the timed solve below is warm-started
    st.ResumeTiming();
    benchmark::DoNotOptimize(pb.hqp.solve(true));
    k = (k + 1) % kStates;
  }
  st.counters["nx"] = Pb::NX;
  st.counters["iters"] = pb.hqp.totalIterations();
}

void jdtCase(benchmark::State& st) {
  auto& w = W();
  auto& c = FD();
  c.computeKinematics(w.q[0], w.v[0]);
  for (auto _ : st) {
    c.computeJdt();
    benchmark::DoNotOptimize(c.kin.gamma.data());
  }
}

template <class Ctrl, class Pb>
void registerPhase(const std::string& name, Ctrl& (*ctrl)(), Pb& (*pb)(), ContactPhase ph) {
  benchmark::RegisterBenchmark((name + "/" + wbc::to_string(ph) + "/tick").c_str(),
                               [ctrl, ph](benchmark::State& st) { tickCase(st, ctrl(), ph); })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((name + "/" + wbc::to_string(ph) + "/qp").c_str(),
                               [ctrl, pb, ph](benchmark::State& st) { qpCase(st, ctrl(), pb(), ph); })->Unit(benchmark::kMicrosecond);
}

// Collects the median of every case for the Table V printout.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_us;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const std::string n = r.benchmark_name();
      const bool is_median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration;
      if (is_median || (single && !median_us.count(r.run_name.str()))) {
        median_us[r.run_name.str()] = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMicrosecond ? 1.0 : 1e-3);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  registerPhase("RD", RD, +[]() -> auto& { return RD().ds; }, ContactPhase::DS);
  registerPhase("RD", RD, +[]() -> auto& { return RD().ls; }, ContactPhase::LS);
  registerPhase("RD", RD, +[]() -> auto& { return RD().rs; }, ContactPhase::RS);
  registerPhase("RD", RD, +[]() -> auto& { return RD().ns; }, ContactPhase::NS);
  registerPhase("FD", FD, +[]() -> auto& { return FD().ds; }, ContactPhase::DS);
  registerPhase("FD", FD, +[]() -> auto& { return FD().ls; }, ContactPhase::LS);
  registerPhase("FD", FD, +[]() -> auto& { return FD().rs; }, ContactPhase::RS);
  registerPhase("FD", FD, +[]() -> auto& { return FD().ns; }, ContactPhase::NS);
  registerPhase("DMC", DMC, +[]() -> auto& { return DMC().ds; }, ContactPhase::DS);
  registerPhase("DMC", DMC, +[]() -> auto& { return DMC().ls; }, ContactPhase::LS);
  registerPhase("DMC", DMC, +[]() -> auto& { return DMC().rs; }, ContactPhase::RS);
  registerPhase("DMC", DMC, +[]() -> auto& { return DMC().ns; }, ContactPhase::NS);
  benchmark::RegisterBenchmark("FD/DS/jdt", jdtCase)->Unit(benchmark::kMicrosecond);
  TableReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);

  struct Row { const char* ph; int fd_nq, rd_nq, fd_nc; double paper_jdt, paper_fd, paper_rd, paper_speedup; };
  using FdP = BipedFdWbc;
  using RdP = BipedRdWbc;
  const Row rows[] = {
      {"DS", FdP::Problem<ContactPhase::DS>::NX, RdP::Problem<ContactPhase::DS>::NX, FdP::Problem<ContactPhase::DS>::N_LOOP_ROWS, 1.621, 645, 473, 26.66},
      {"LS", FdP::Problem<ContactPhase::LS>::NX, RdP::Problem<ContactPhase::LS>::NX, FdP::Problem<ContactPhase::LS>::N_LOOP_ROWS, 1.423, 490, 376, 23.27},
      {"RS", FdP::Problem<ContactPhase::RS>::NX, RdP::Problem<ContactPhase::RS>::NX, FdP::Problem<ContactPhase::RS>::N_LOOP_ROWS, 1.423, 490, 376, 23.27},
      {"NS", FdP::Problem<ContactPhase::NS>::NX, RdP::Problem<ContactPhase::NS>::NX, FdP::Problem<ContactPhase::NS>::N_LOOP_ROWS, 0.977, 225 / (1 - 0.245), 225, 24.50}};
  auto get = [&](const std::string& k) { return rep.median_us.count(k) ? rep.median_us[k] : -1.0; };
  std::string md = "| CP | FD n_q | FD n_c | RD n_q | RD n_c | JDT µs | FD QP µs | RD QP µs | QP speed-up % | FD tick µs | RD tick µs | tick speed-up % | DMC tick µs | paper FD / RD QP µs | paper speed-up % |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string js = "[\n";
  const double jdt = get("FD/DS/jdt");
  for (const auto& r : rows) {
    const std::string p = r.ph;
    const double fq = get("FD/" + p + "/qp"), rq = get("RD/" + p + "/qp"), ft = get("FD/" + p + "/tick"),
                 rt = get("RD/" + p + "/tick"), dt = get("DMC/" + p + "/tick");
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %d | %d | %d | 0 | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f / %.0f | %.2f |\n",
                  r.ph, r.fd_nq, r.fd_nc, r.rd_nq, jdt, fq, rq, 100 * (fq - rq) / fq, ft, rt, 100 * (ft - rt) / ft, dt,
                  r.paper_fd, r.paper_rd, r.paper_speedup);
    md += line;
    std::snprintf(line, sizeof line,
                  "  {\"phase\": \"%s\", \"fd_nq\": %d, \"rd_nq\": %d, \"jdt_us\": %.4f, \"fd_qp_us\": %.3f, \"rd_qp_us\": %.3f, "
                  "\"fd_tick_us\": %.3f, \"rd_tick_us\": %.3f, \"dmc_tick_us\": %.3f}%s\n",
                  r.ph, r.fd_nq, r.rd_nq, jdt, fq, rq, ft, rt, dt, p == "NS" ? "" : ",");
    js += line;
  }
  js += "]\n";
  std::printf("\nTable V (medians; paper: i7-1195G7, qpOASES, JDT %.3f/%.3f/%.3f µs for DS/LS/NS)\n%s", 1.621, 1.423, 0.977, md.c_str());
  if (FILE* f = std::fopen("bench_rd_vs_fd.md", "w")) { std::fputs(md.c_str(), f); std::fclose(f); }
  if (FILE* f = std::fopen("bench_rd_vs_fd.json", "w")) { std::fputs(js.c_str(), f); std::fclose(f); }
  benchmark::Shutdown();
  return 0;
}
