// Dynamics-core timings on the reference biped (nv = 34, 21 bodies), and, when MuJoCo 2.2.2 is
// found at configure time, MuJoCo's corresponding stages on models/biped.xml in the same binary
// and run, on the same 64 states. A table of ratios spwbc / MuJoCo is printed after the run.
// Run: ./bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"
#include "biped_runtime_axis_tree.hpp"  // tests/common: the biped with run-time-axis JointRevolute

#ifdef SPWBC_BENCH_MUJOCO
#include <mujoco/mujoco.h>

#include "sim/mujoco_state.hpp"  // examples/: the one spwbc <-> MuJoCo state map
#endif

using namespace spwbc;
using robots::BipedTree;

namespace {
constexpr int kStates = 64;
constexpr int NQ = BipedTree::NQ, NV = BipedTree::NV;

#ifdef SPWBC_BENCH_MUJOCO
/// models/biped.xml loaded with equalities and contacts off (the plain tree dynamics spwbc
/// computes), and the 64 states in MuJoCo's coordinates, converted by the map the backend and the
/// tests use (examples/sim/mujoco_state.hpp): qpos, qvel = P v and qacc = P v̇ + Ṗ v.
struct Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  sim::MujocoStateMap<BipedTree> map;  // map.body(i): MuJoCo body id of spwbc body i
  std::array<std::array<double, NQ>, kStates> qpos{};
  std::array<std::array<double, NV>, kStates> qvel{}, qacc{};
  std::array<double, 3 * NV> jacp{}, jacr{};

  bool load(const Model<BipedTree>& model) {
    char err[1024] = "";
    m = mj_loadXML(SPWBC_SOURCE_DIR "/models/biped.xml", nullptr, err, sizeof(err));
    if (!m || !map.init(m, model)) return false;
    m->opt.disableflags |= mjDSBL_EQUALITY | mjDSBL_CONTACT;
    d = mj_makeData(m);
    return true;
  }
  void convert(int k, const Vec<NQ>& q, const Vec<NV>& v, const Vec<NV>& a) {
    const auto kk = std::size_t(k);
    map.toMujoco(q, v, qpos[kk].data(), qvel[kk].data());
    Eigen::Map<Vec<NV>>(qacc[kk].data()) = map.velocityMap(q) * a + map.velocityMapDotTimes(q, v);
  }
  void set(std::size_t k) {
    mju_copy(d->qpos, qpos[k].data(), NQ);
    mju_copy(d->qvel, qvel[k].data(), NV);
    mju_copy(d->qacc, qacc[k].data(), NV);
  }
  ~Mujoco() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};
#endif

struct States {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedData data;
  Model<test::BipedRuntimeAxisTree> rt_model = test::makeBipedRuntimeAxisModel();
  Data<test::BipedRuntimeAxisTree> rt_data;
  std::array<Vec<NQ>, kStates> q;
  std::array<Vec<NV>, kStates> v, a;
#ifdef SPWBC_BENCH_MUJOCO
  Mujoco mj;
  bool have_mj = false;
#endif
  States() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < kStates; ++k) {
      randomConfiguration(model, rng, q[std::size_t(k)]);
      for (int i = 0; i < NV; ++i) {
        v[std::size_t(k)][i] = u(rng);
        a[std::size_t(k)][i] = u(rng);
      }
    }
#ifdef SPWBC_BENCH_MUJOCO
    have_mj = mj.load(model);
    if (have_mj)
      for (int k = 0; k < kStates; ++k)
        mj.convert(k, q[std::size_t(k)], v[std::size_t(k)], a[std::size_t(k)]);
#endif
  }
};
States& S() {
  static States s;
  return s;
}
bool haveMujoco() {
#ifdef SPWBC_BENCH_MUJOCO
  return S().have_mj;
#else
  return false;
#endif
}

/// Every case, so that main can fix their iteration counts.
std::vector<benchmark::internal::Benchmark*>& registry() {
  static std::vector<benchmark::internal::Benchmark*> r;
  return r;
}
#define SPWBC_BENCHMARK(fn)                                          \
  [[maybe_unused]] static benchmark::internal::Benchmark* const reg_##fn = \
      registry().emplace_back(benchmark::RegisterBenchmark(#fn, fn))

template <class F>
void loop(benchmark::State& st, F&& f) {
  auto& s = S();
  std::size_t k = 0;
  for (auto _ : st) {
    f(s, k);
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

/// What the WBC's tree-kinematics fill reads after the dynamics pass (robots/biped_wbc.hpp):
/// body + two foot frame Jacobians (LWA), 8 sole-vertex point Jacobians, 3 frame bias accelerations.
struct TickOut {
  Mat<6, NV> Jframe[3];
  Mat<3, NV> Jvert[8];
  Motion dJv[3];
};
TickOut& tickOut() {
  static TickOut t;
  return t;
}
template <class M, class D>
void readTickTerms(const M& model, const D& data) {
  auto& t = tickOut();
  const int frames[3] = {0, robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  const Vector3 vertex(0.1, 0.04, -0.06);
  for (int f = 0; f < 3; ++f)
    getFrameJacobian(model, data, frames[f], SE3(), ReferenceFrame::LocalWorldAligned, t.Jframe[f]);
  for (int p = 0; p < 8; ++p) getPointJacobian(model, data, frames[1 + p / 4], vertex, t.Jvert[p]);
  for (int f = 0; f < 3; ++f)
    t.dJv[f] = frameBiasAcceleration(model, data, frames[f], SE3(), ReferenceFrame::LocalWorldAligned);
  benchmark::DoNotOptimize(&t);
}
}  // namespace

static void fk_placements(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { forwardKinematics(s.model, s.data, s.q[k]); });
}
static void fk_pos_vel_acc(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { forwardKinematics(s.model, s.data, s.q[k], s.v[k], s.a[k]); });
}
static void jacobians_all_joints(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeJointJacobians(s.model, s.data, s.q[k]); });
}
static void jacobian_frame_foot(benchmark::State& st) {
  static Mat<6, NV> J;
  computeJointJacobians(S().model, S().data, S().q[0]);
  loop(st, [](States& s, std::size_t) {
    getFrameJacobian(s.model, s.data, 6, SE3(), ReferenceFrame::LocalWorldAligned, J);
    benchmark::DoNotOptimize(J.data());
  });
}
static void jdotv_all_bodies(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeBiasAccelerations(s.model, s.data, s.q[k], s.v[k]); });
}
static void rnea(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { spwbc::rnea(s.model, s.data, s.q[k], s.v[k], s.a[k]); });
}
static void nle(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { nonLinearEffects(s.model, s.data, s.q[k], s.v[k]); });
}
static void gravity(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeGeneralizedGravity(s.model, s.data, s.q[k]); });
}
static void crba(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { spwbc::crba(s.model, s.data, s.q[k]); });
}
static void com(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { benchmark::DoNotOptimize(centerOfMass(s.model, s.data, s.q[k])); });
}
static void com_jacobian(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { benchmark::DoNotOptimize(jacobianCenterOfMass(s.model, s.data, s.q[k])); });
}
/// The full tick's kinematics and dynamics fill as separate calls (what the WBC's
/// detail::fillTreeKinematics does): crba (placements, joint Jacobians, H), nonLinearEffects
/// (C + g), computeBiasAccelerations, then the frame / point Jacobians and J̇v reads.
static void tick_fill_separate(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) {
    spwbc::crba(s.model, s.data, s.q[k]);
    nonLinearEffects(s.model, s.data, s.q[k], s.v[k]);
    computeBiasAccelerations(s.model, s.data, s.q[k], s.v[k]);
    readTickTerms(s.model, s.data);
  });
}

/// The same fill from one pass: computeAllTerms, then the same reads.
static void tick_fill_all_terms(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) {
    computeAllTerms(s.model, s.data, s.q[k], s.v[k]);
    readTickTerms(s.model, s.data);
  });
}
static void all_terms(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeAllTerms(s.model, s.data, s.q[k], s.v[k]); });
}

// The same cases on the biped with run-time-axis revolute joints (JointRevolute: what the axis types save).
static void runtime_axis_jacobians_all_joints(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeJointJacobians(s.rt_model, s.rt_data, s.q[k]); });
}
static void runtime_axis_rnea(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { spwbc::rnea(s.rt_model, s.rt_data, s.q[k], s.v[k], s.a[k]); });
}
static void runtime_axis_nle(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { nonLinearEffects(s.rt_model, s.rt_data, s.q[k], s.v[k]); });
}
static void runtime_axis_crba(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { spwbc::crba(s.rt_model, s.rt_data, s.q[k]); });
}
static void runtime_axis_all_terms(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) { computeAllTerms(s.rt_model, s.rt_data, s.q[k], s.v[k]); });
}
static void runtime_axis_tick_fill_all_terms(benchmark::State& st) {
  loop(st, [](States& s, std::size_t k) {
    computeAllTerms(s.rt_model, s.rt_data, s.q[k], s.v[k]);
    readTickTerms(s.rt_model, s.rt_data);
  });
}

SPWBC_BENCHMARK(fk_placements);
SPWBC_BENCHMARK(fk_pos_vel_acc);
SPWBC_BENCHMARK(jacobians_all_joints);
SPWBC_BENCHMARK(jacobian_frame_foot);
SPWBC_BENCHMARK(jdotv_all_bodies);
SPWBC_BENCHMARK(rnea);
SPWBC_BENCHMARK(nle);
SPWBC_BENCHMARK(gravity);
SPWBC_BENCHMARK(crba);
SPWBC_BENCHMARK(com);
SPWBC_BENCHMARK(com_jacobian);
SPWBC_BENCHMARK(tick_fill_separate);
SPWBC_BENCHMARK(all_terms);
SPWBC_BENCHMARK(tick_fill_all_terms);
SPWBC_BENCHMARK(runtime_axis_jacobians_all_joints);
SPWBC_BENCHMARK(runtime_axis_rnea);
SPWBC_BENCHMARK(runtime_axis_nle);
SPWBC_BENCHMARK(runtime_axis_crba);
SPWBC_BENCHMARK(runtime_axis_all_terms);
SPWBC_BENCHMARK(runtime_axis_tick_fill_all_terms);

namespace {
/// A spwbc case and the MuJoCo case that does the same work, with the MuJoCo stages it contains.
struct Pair {
  const char* ours;
  const char* mujoco;
  const char* stages;
};
constexpr Pair kPairs[] = {
    {"fk_placements", "mj_placements", "mj_kinematics"},
    {"jacobians_all_joints", "mj_joint_subspaces", "mj_kinematics + mj_comPos (cdof: every joint's motion subspace)"},
    {"jacobian_frame_foot", "mj_jac_foot", "mj_jac (one body, after the position stages)"},
    {"rnea", "mj_rnea", "mj_kinematics + mj_comPos + mj_comVel + mj_rne(flg_acc=1)"},
    {"nle", "mj_nle", "mj_kinematics + mj_comPos + mj_comVel + mj_rne(flg_acc=0)"},
    {"crba", "mj_H", "mj_kinematics + mj_comPos + mj_crb (sparse qM, no mj_fullM)"},
    {"tick_fill_separate", "mj_tick_fill",
     "mj_kinematics + mj_comPos + mj_crb + mj_comVel + mj_rne(0) + 11 mj_jac + mj_rnePostConstraint"},
    {"tick_fill_all_terms", "mj_tick_fill", "as above"},
    {"runtime_axis_jacobians_all_joints", "mj_joint_subspaces", "as jacobians_all_joints"},
    {"runtime_axis_rnea", "mj_rnea", "as rnea"},
    {"runtime_axis_nle", "mj_nle", "as nle"},
    {"runtime_axis_crba", "mj_H", "as crba"},
    {"runtime_axis_tick_fill_all_terms", "mj_tick_fill", "as tick_fill_separate"},
};
}  // namespace

#ifdef SPWBC_BENCH_MUJOCO
namespace {
template <class F>
void mjLoop(benchmark::State& st, F&& f) {
  auto& s = S();
  if (!s.have_mj) {
    st.SkipWithError("models/biped.xml did not load");
    return;
  }
  std::size_t k = 0;
  for (auto _ : st) {
    s.mj.set(k);
    f(s.mj.m, s.mj.d);
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}
}  // namespace
static void mj_placements(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) { mj_kinematics(m, d); });
}
static void mj_joint_subspaces(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
  });
}
static void mj_jac_foot(benchmark::State& st) {
  auto& s = S();
  if (s.have_mj) {
    s.mj.set(0);
    mj_kinematics(s.mj.m, s.mj.d);
    mj_comPos(s.mj.m, s.mj.d);
  }
  loop(st, [](States& s, std::size_t) {
    const int b = s.mj.map.body(robots::BipedBodies::foot[0]);
    mj_jac(s.mj.m, s.mj.d, s.mj.jacp.data(), s.mj.jacr.data(), s.mj.d->xpos + 3 * b, b);
    benchmark::DoNotOptimize(s.mj.jacp.data());
  });
}
static void mj_rnea(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 1, d->qfrc_inverse);
  });
}
static void mj_nle(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
  });
}
static void mj_H(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
  });
}
static void mj_tick_fill(benchmark::State& st) {
  mjLoop(st, [](const mjModel* m, mjData* d) {
    auto& mj = S().mj;
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    const int frames[3] = {0, robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
    for (int f = 0; f < 3; ++f) {
      const int b = mj.map.body(frames[f]);
      mj_jac(m, d, mj.jacp.data(), mj.jacr.data(), d->xpos + 3 * b, b);
    }
    for (int p = 0; p < 8; ++p) {
      const int b = mj.map.body(frames[1 + p / 4]);
      mj_jac(m, d, mj.jacp.data(), nullptr, d->xpos + 3 * b, b);
    }
    mju_zero(d->qacc, NV);  // bias accelerations: cacc at v̇ = 0
    mj_rnePostConstraint(m, d);
  });
}
SPWBC_BENCHMARK(mj_placements);
SPWBC_BENCHMARK(mj_joint_subspaces);
SPWBC_BENCHMARK(mj_jac_foot);
SPWBC_BENCHMARK(mj_rnea);
SPWBC_BENCHMARK(mj_nle);
SPWBC_BENCHMARK(mj_H);
SPWBC_BENCHMARK(mj_tick_fill);
#endif

namespace {
/// Console output plus, at the end, the table spwbc / MuJoCo of the median (or single-run) CPU
/// times (CPU rather than wall time: the machine is shared, and wall time counts descheduling).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double ns = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") median_[name] = ns;
      else if (r.run_type == Run::RT_Iteration) single_[name] = ns;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-22s %10s %-20s %10s %7s  %s\n", "spwbc case", "CPU ns", "MuJoCo case", "CPU ns",
                "ratio", "MuJoCo stages");
    for (const Pair& p : kPairs) {
      const double a = time(p.ours), b = time(p.mujoco);
      if (a < 0) continue;
      if (b < 0)
        std::printf("%-22s %10.1f %-20s %10s %7s  %s\n", p.ours, a, p.mujoco, "-", "-",
                    haveMujoco() ? "(MuJoCo case not run: --benchmark_filter)" : "(MuJoCo not built or models/biped.xml not loaded)");
      else
        std::printf("%-22s %10.1f %-20s %10.1f %7.2f  %s\n", p.ours, a, p.mujoco, b, a / b, p.stages);
    }
  }

 private:
  double time(const std::string& n) const {
    if (auto it = median_.find(n); it != median_.end()) return it->second;
    if (auto it = single_.find(n); it != single_.end()) return it->second;
    return -1;
  }
  std::map<std::string, double> median_, single_;
};
#ifdef SPWBC_BENCH_MUJOCO
/// The MuJoCo cases compute what the spwbc ones do on the same states: over the 64 states, the
/// worst |τ − Pᵀ τ_mj| of RNEA (τ_mj = mj_rne with qacc) and |H − Pᵀ H_mj P| of CRBA (mj_fullM),
/// relative to the largest entry. Printed before the run; the MuJoCo tests bound the same to 1e-12.
void printAgreement() {
  auto& s = S();
  if (!s.have_mj) return;
  double e_tau = 0, e_h = 0;
  std::array<double, NV * NV> hm{};
  std::array<double, NV> tm{};
  for (int k = 0; k < kStates; ++k) {
    const auto kk = std::size_t(k);
    s.mj.set(kk);
    mj_kinematics(s.mj.m, s.mj.d);
    mj_comPos(s.mj.m, s.mj.d);
    mj_comVel(s.mj.m, s.mj.d);
    mj_rne(s.mj.m, s.mj.d, 1, tm.data());
    mj_crb(s.mj.m, s.mj.d);
    mj_fullM(s.mj.m, hm.data(), s.mj.d->qM);
    const Mat<NV, NV> P = s.mj.map.velocityMap(s.q[kk]);
    const Vec<NV> tau = P.transpose() * Eigen::Map<const Vec<NV>>(tm.data());
    const Mat<NV, NV> H = P.transpose() * Eigen::Map<const Eigen::Matrix<double, NV, NV, Eigen::RowMajor>>(hm.data()) * P;
    const Vec<NV>& ours = rnea(s.model, s.data, s.q[kk], s.v[kk], s.a[kk]);
    e_tau = std::max(e_tau, (ours - tau).cwiseAbs().maxCoeff() / tau.cwiseAbs().maxCoeff());
    crba(s.model, s.data, s.q[kk]);
    e_h = std::max(e_h, (s.data.M - H).cwiseAbs().maxCoeff() / H.cwiseAbs().maxCoeff());
  }
  std::printf("spwbc vs MuJoCo on the %d states (relative, worst): RNEA tau %.1e, CRBA H %.1e\n", kStates, e_tau, e_h);
}
#endif
}  // namespace

int main(int argc, char** argv) {
  // --spwbc_iterations=N: run every case for exactly N iterations (instruction profiles:
  // callgrind's count divided by N is the per-call count).
  long iterations = 0;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--spwbc_iterations=", 0) == 0) iterations = std::stol(arg.substr(19));
    else argv[kept++] = argv[i];
  }
  argc = kept;
  if (iterations > 0)
    for (auto* b : registry()) b->Iterations(iterations);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  S();  // build the states (and load MuJoCo) before any case runs, outside every case's profile
#ifdef SPWBC_BENCH_MUJOCO
  printAgreement();
#endif
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
