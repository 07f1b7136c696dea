// No heap in one estimator tick: the kinematic foot measurement through the loops, the IMU
// prediction, both foot updates (fused, rejected, anchored, no contact), the failure paths (NaN
// IMU, NaN kinematics, divergence), the flat-ground prior and writeBase.
#include <gtest/gtest.h>

#include <spwbc/estimation/estimation.hpp>
#include <spwbc/robots/biped_stance.hpp>

#include <limits>

#include "alloc_counter.hpp"

namespace spwbc::estimation {
namespace {

TEST(EstimationNoMalloc, PredictUpdateAndFootKinematics) {
  using LS = robots::BipedLoops;
  const auto model = robots::makeBipedModel();
  const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static FootKinematicsData<LS> kd;
  static BloeschEkf<2> ekf;
  Vec<39> q;
  ASSERT_TRUE(robots::bipedCrouchedConfiguration(model, lm, q));
  Vec<34> v = Vec<34>::Zero();
  const std::array<int, 2> bodies{robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  const std::array<Vector3, 2> points{Vector3(0.03, 0, -0.06), Vector3(0.03, 0, -0.06)};
  const Vec<12> sigma = Vec<12>::Constant(1e-4);
  std::array<Vector3, 2> s;
  std::array<Mat<3, 12>, 2> J;
  ekf.settings().ground_height_noise = 0.01;  // foot 1 lifts at k = 20: the prior's height, then its updates
  ASSERT_EQ(ekf.initialize(q.head<3>(), Matrix3::Identity()), EstimatorStatus::Ok);
  hardware::ImuReading imu;
  imu.acc = Vector3(0.01, -0.02, 9.81);
  imu.gyro = Vector3(0.001, 0.002, -0.001);
  int ok = 0;
  long allocs;
  {
    test::NoMallocScope scope;
    for (int k = 0; k < 50; ++k) {
      ok += footKinematics(model, data, lm, ld, q, bodies, points, kd, s, J) == EstimatorStatus::Ok;
      ok += ekf.predict(imu, 1e-3) == EstimatorStatus::Ok;
      for (int i = 0; i < 2; ++i) ok += int(ekf.update(i, k != 20 || i == 0, s[std::size_t(i)], J[std::size_t(i)], sigma));
      ekf.writeBase(q, v);
    }
    // Failure paths: slip (outlier), NaN IMU, NaN kinematics, divergence.
    ok += int(ekf.update(0, true, Vector3(s[0] + Vector3(0.2, 0, 0)), J[0], sigma));
    hardware::ImuReading bad = imu;
    bad.gyro.x() = std::numeric_limits<Scalar>::quiet_NaN();
    ok += int(ekf.predict(bad, 1e-3));
    ok += int(ekf.update(1, true, Vector3::Constant(std::numeric_limits<Scalar>::quiet_NaN()), J[1], sigma));
    bad = imu;
    bad.acc.x() = 1e200;
    ok += int(ekf.predict(bad, 1e-3));
    static SoleRotationGate<2> gate;
    for (int k = 0; k < 20; ++k) ok += gate.update({exp3(Vector3(0.01 * k, 0, 0)), Matrix3::Identity()}, 1e-3)[0];
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_TRUE(ekf.groundHeightSet());
  EXPECT_GT(ok, 100);
  EXPECT_TRUE(ekf.state().allFinite());
}

}  // namespace
}  // namespace spwbc::estimation
