// Time per tick of the floating-base estimator (spwbc/estimation): the EKF's IMU prediction, its
// update with two feet, the kinematic foot measurement of the reference biped through its ankle
// loops (s_i and ∂s_i/∂q_enc), and the whole estimator tick (kinematics + predict + 2 updates).
// Consecutive ticks of a standing robot with small motions, so the filter runs its normal path.
#include <benchmark/benchmark.h>

#include <spwbc/estimation/estimation.hpp>
#include <spwbc/robots/biped_stance.hpp>

#include "reference_estimator.hpp"  // BloeschEkf<2>: compiled once in spwbc_reference_controllers

#include <cmath>

namespace {

using namespace spwbc;
using namespace spwbc::estimation;

struct Fixture {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedLoopModel lm = robots::makeBipedLoopModel(model);
  robots::BipedData data;
  robots::BipedLoopData ld;
  FootKinematicsData<robots::BipedLoops> kd;
  BloeschEkf<2> ekf;
  Vec<39> q;
  Vec<34> v = Vec<34>::Zero();
  std::array<int, 2> bodies{robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  std::array<Vector3, 2> points{Vector3(0.03, 0, -0.06), Vector3(0.03, 0, -0.06)};
  std::array<Vector3, 2> s;
  std::array<Mat<3, 12>, 2> J;
  Vec<12> sigma = Vec<12>::Constant(1.1e-4);
  hardware::ImuReading imu;
  long k = 0;

  Fixture() {
    robots::bipedCrouchedConfiguration(model, lm, q);
    ekf.initialize(q.head<3>(), Matrix3::Identity());
    footKinematics(model, data, lm, ld, q, bodies, points, kd, s, J);
    for (int i = 0; i < 2; ++i) ekf.update(i, true, s[std::size_t(i)], J[std::size_t(i)], sigma);
  }
  /// A slowly rocking IMU reading (about 1 mrad/s, 1e-3 m/s²) at tick k.
  const hardware::ImuReading& nextImu() {
    const Scalar t = 1e-3 * Scalar(k++);
    imu.gyro = Vector3(1e-3 * std::sin(3 * t), 1e-3 * std::cos(2 * t), 0);
    imu.acc = Vector3(1e-3 * std::sin(t), 0, 9.81);
    return imu;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_EkfPredict(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const EstimatorStatus r = f.ekf.predict(f.nextImu(), 1e-3);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfUpdateTwoFeet(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    for (int i = 0; i < 2; ++i) {
      const EstimatorStatus r = f.ekf.update(i, true, f.s[std::size_t(i)], f.J[std::size_t(i)], f.sigma);
      benchmark::DoNotOptimize(r);
    }
  }
}
BENCHMARK(BM_EkfUpdateTwoFeet);

void BM_FootKinematicsBiped(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const EstimatorStatus r = footKinematics(f.model, f.data, f.lm, f.ld, f.q, f.bodies, f.points, f.kd, f.s, f.J);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_FootKinematicsBiped);

void BM_EstimatorTick(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    footKinematics(f.model, f.data, f.lm, f.ld, f.q, f.bodies, f.points, f.kd, f.s, f.J);
    f.ekf.predict(f.nextImu(), 1e-3);
    for (int i = 0; i < 2; ++i) f.ekf.update(i, true, f.s[std::size_t(i)], f.J[std::size_t(i)], f.sigma);
    f.ekf.writeBase(f.q, f.v);
    benchmark::DoNotOptimize(f.q.data());
  }
}
BENCHMARK(BM_EstimatorTick);

}  // namespace

BENCHMARK_MAIN();
