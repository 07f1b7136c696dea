// Dynamics-core timings on the reference biped (nv = 34, 21 bodies).
// Run: ./bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using robots::BipedTree;

namespace {
constexpr int kStates = 64;
struct States {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedData data;
  std::array<Vec<39>, kStates> q;
  std::array<Vec<34>, kStates> v, a;
  States() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < kStates; ++k) {
      randomConfiguration(model, rng, q[std::size_t(k)]);
      for (int i = 0; i < 34; ++i) {
        v[std::size_t(k)][i] = u(rng);
        a[std::size_t(k)][i] = u(rng);
      }
    }
  }
};
States& S() {
  static States s;
  return s;
}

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
  static Mat<6, 34> J;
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

BENCHMARK(fk_placements);
BENCHMARK(fk_pos_vel_acc);
BENCHMARK(jacobians_all_joints);
BENCHMARK(jacobian_frame_foot);
BENCHMARK(jdotv_all_bodies);
BENCHMARK(rnea);
BENCHMARK(nle);
BENCHMARK(gravity);
BENCHMARK(crba);
BENCHMARK(com);
BENCHMARK(com_jacobian);
BENCHMARK_MAIN();
