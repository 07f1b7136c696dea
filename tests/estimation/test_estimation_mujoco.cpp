// The estimator on a recorded MuJoCo run: the reference biped stands under RD-WBC (which reads
// the ground truth here) and takes two 10 N·s pushes (Fig. 7's ball, sagittal then coronal),
// while the EKF runs alongside on simulated sensors only (sim_sensors.hpp: a noisy, biased,
// quantised IMU and quantised encoders; no ground truth). Its estimate is compared with MuJoCo's
// free joint: base velocity, roll / pitch and height RMSE. Writes estimation_mujoco_<imu>.csv
// into the build directory (scripts/plot_estimation.py plots it, docs/estimation.md).
#include <gtest/gtest.h>

#include <mujoco_backend.hpp>
#include <reference_controllers.hpp>
#include <sim_robots.hpp>
#include <sim_sensors.hpp>

#include <spwbc/estimation/estimation.hpp>
#include <spwbc/hardware/hardware.hpp>
#include <spwbc/robots/biped_stance.hpp>
#include <spwbc/wbc/hold_references.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "estimation_fixture.hpp"

namespace spwbc::estimation {
namespace {

using robots::BipedTree;
constexpr Scalar kDeg = 180.0 / 3.14159265358979323846;

struct MujocoErrors {
  Scalar v_rmse = 0, tilt_rmse = 0, z_rmse = 0, v_max = 0, tilt_max = 0, z_max = 0;
  Scalar xy_drift = 0, yaw_drift = 0;
  Scalar sole_motion = 0;  // largest displacement of a true sole centre from its start [m]
  int rejected = 0, not_ok = 0, no_contact = 0;
  bool fell = false;
};

MujocoErrors runStandingWithPushes(sim::ImuModel imu_model, const std::string& csv) {
  const robots::BipedModel model = robots::makeBipedModel();
  const robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static FootKinematicsData<robots::BipedLoops> kd;
  Vec<39> q0;
  EXPECT_TRUE(robots::bipedCrouchedConfiguration(model, loops, q0));
  sim::MujocoBackend robot(SPWBC_BIPED_MJCF);
  EXPECT_TRUE(robot.ok()) << robot.error();
  {  // floor / sole friction margin, as biped_sim (the controller's pyramids assume 0.6)
    mjModel* m = robot.mjModelPtr();
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_condim[g] >= 3) m->geom_friction[3 * g] = 1.0;
  }
  robot.resetTo(q0, Vec<34>::Zero());
  const auto params = robots::bipedParameters();
  auto ctrl = std::make_unique<robots::BipedRdWbc>(model, loops, params);  // spwbc_reference_controllers

  // References: the pelvis held at its start pose, the feet where they start, half the weight each.
  robots::BipedReferences ref = wbc::holdReferences(model, data, params, q0);
  ref.frame[robots::BipedFrames::pelvis].R = Matrix3::Identity();

  // Sensors and estimator. The filter's noise densities follow the sensors' per-sample values.
  sim::SimSensorOptions so;
  so.imu_model = imu_model;
  sim::SimSensors sensors(so);
  sensors.reset(robot);
  const Scalar dt = robot.period();
  EkfSettings es;
  es.acc_noise = so.acc.sigma * std::sqrt(dt);
  es.gyro_noise = so.gyro.sigma * std::sqrt(dt);
  BloeschEkf<2> ekf(es);
  ContactDetector<2> contacts;
  contacts.reset(true);  // standing on both feet at t = 0
  const Vec<12> enc_sigma = Vec<12>::Constant(so.encoderSigma());
  Vector3 sole = Vector3::Zero();
  for (const auto& x : robots::bipedGeometry().foot_vertices) sole += 0.25 * x;
  const std::array<int, 2> feet{robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  const std::array<Vector3, 2> points{sole, sole};
  // The world frame of the estimate: the unobservable x, y, yaw (and the initial height and
  // tilt) taken from the truth at t = 0; the velocity starts at 0, the biases at 0.
  {
    const hardware::RobotReading r0 = robot.read();
    ekf.initialize(r0.base_pose.head<3>(),
                   Quaternion(r0.base_pose[6], r0.base_pose[3], r0.base_pose[4], r0.base_pose[5]).toRotationMatrix());
  }

  Vec<39> q = q0, qe = q0;
  Vec<34> v = Vec<34>::Zero(), ve = Vec<34>::Zero();
  hardware::StateUpdateOptions est_opt;
  est_opt.base_from_ground_truth = false;
  robots::WbcOutput out;
  hardware::JointCommand cmd;
  const Scalar T = 6.0;
  const long n = long(std::lround(T / dt));
  const long push1 = long(std::lround(2.0 / dt)), push2 = long(std::lround(4.0 / dt));
  MujocoErrors e;
  int samples = 0;
  std::vector<std::array<float, 18>> log;
  static robots::BipedData data_true;
  Vec<39> q_true;
  Vec<34> v_true;
  std::array<Vector3, 2> sole0;
  robot.trueState(q_true, v_true);
  forwardKinematics(model, data_true, q_true);
  for (int i = 0; i < 2; ++i) sole0[std::size_t(i)] = data_true.oMi[std::size_t(feet[std::size_t(i)])].actPoint(sole);
  log.reserve(std::size_t(n));
  for (long k = 0; k < n; ++k) {
    // --- controller on the ground truth
    const hardware::RobotReading r = robot.read();
    if (!hardware::updateBipedState(model, data, loops, ld, r, q, v).ok()) ++e.not_ok;
    if (ctrl->tick(q, v, ref, out) != wbc::WbcStatus::Ok) ++e.not_ok;
    for (int i = 0; i < 12; ++i) {
      const bool motor = (i % 6) >= 4;
      const Scalar a = out.fallback ? 0 : out.vdot[BipedTree::actuated_v[std::size_t(i)]];
      cmd.tau_ff[i] = out.tau[i];
      cmd.q_des[i] = r.q_act[i] + r.v_act[i] * dt + 0.5 * a * dt * dt;
      cmd.v_des[i] = r.v_act[i] + a * dt;
      cmd.kp[i] = motor ? 10.0 : 30.0;
      cmd.kd[i] = motor ? 0.3 : 1.0;
    }
    robot.write(cmd);
    if (k == push1) robot.applyImpulse(robots::BipedBodies::pelvis, Vector3(10, 0, 0));
    if (k == push2) robot.applyImpulse(robots::BipedBodies::pelvis, Vector3(0, 10, 0));
    robot.step();

    // --- estimator on the simulated sensors (the IMU covers the period just simulated)
    const hardware::RobotReading rs = sensors.read(robot);
    const auto su = hardware::updateBipedState(model, data, loops, ld, rs, qe, ve, est_opt);
    if (su.status != hardware::StateUpdateStatus::Ok) ++e.not_ok;
    if (ekf.predict(rs.imu, dt) != EstimatorStatus::Ok) ++e.not_ok;
    std::array<Vector3, 2> s;
    std::array<Mat<3, 12>, 2> J;
    if (footKinematics(model, data, loops, ld, qe, feet, points, kd, s, J) != EstimatorStatus::Ok) ++e.not_ok;
    // Contact from the controller's contact wrenches of this tick (normal force, world z): a foot
    // that the push unloads (the right one lifts after the coronal push) is not used, and is
    // re-anchored after it lands.
    const auto& contact = contacts.update({out.wrench[0][5], out.wrench[1][5]});
    for (int i = 0; i < 2; ++i) {
      const EstimatorStatus st = ekf.update(i, contact[std::size_t(i)], s[std::size_t(i)], J[std::size_t(i)], enc_sigma);
      e.no_contact += st == EstimatorStatus::NoContact;
      e.rejected += st == EstimatorStatus::RejectedOutlier;
      e.not_ok += st != EstimatorStatus::Ok && st != EstimatorStatus::Anchored &&
                  st != EstimatorStatus::RejectedOutlier && st != EstimatorStatus::NoContact;
    }
    ekf.writeBase(qe, ve);

    // --- errors against the truth
    const hardware::RobotReading g = robot.read();
    const Matrix3 R = Quaternion(g.base_pose[6], g.base_pose[3], g.base_pose[4], g.base_pose[5]).toRotationMatrix();
    const Vector3 vel = R * g.base_twist.tail<3>();
    const Scalar ev = (ekf.velocity() - vel).norm(), et = test::tiltError(ekf.rotation(), R),
                 ez = std::abs(ekf.position().z() - g.base_pose[2]);
    e.v_rmse += ev * ev;
    e.tilt_rmse += et * et;
    e.z_rmse += ez * ez;
    e.v_max = std::max(e.v_max, ev);
    e.tilt_max = std::max(e.tilt_max, et);
    e.z_max = std::max(e.z_max, ez);
    ++samples;
    if (std::acos(std::clamp(R(2, 2), Scalar(-1), Scalar(1))) > 0.6) {
      e.fell = true;
      break;
    }
    const Matrix3& Re = ekf.rotation();
    auto rp = [](const Matrix3& M, Scalar& roll, Scalar& pitch) {
      roll = std::atan2(M(2, 1), M(2, 2));
      pitch = std::asin(std::clamp(-M(2, 0), Scalar(-1), Scalar(1)));
    };
    Scalar roll, pitch, roll_e, pitch_e;
    rp(R, roll, pitch);
    rp(Re, roll_e, pitch_e);
    const Matrix3 dR = Re * R.transpose();
    log.push_back({float(g.time), float(vel.x()), float(vel.y()), float(vel.z()), float(ekf.velocity().x()),
                   float(ekf.velocity().y()), float(ekf.velocity().z()), float(roll), float(pitch), float(roll_e),
                   float(pitch_e), float(g.base_pose[2]), float(ekf.position().z()),
                   float((ekf.position() - g.base_pose.head<3>()).head<2>().norm()),
                   float(std::atan2(dR(1, 0), dR(0, 0))), float(ekf.mahalanobis2(0)), 0.f, 0.f});
    // How far the true sole centres moved (the filter assumes they stay put while in contact).
    robot.trueState(q_true, v_true);
    forwardKinematics(model, data_true, q_true);
    for (int i = 0; i < 2; ++i) {
      const Scalar m = (data_true.oMi[std::size_t(feet[std::size_t(i)])].actPoint(sole) - sole0[std::size_t(i)]).norm();
      log.back()[16 + std::size_t(i)] = float(m);
      e.sole_motion = std::max(e.sole_motion, m);
    }
  }
  e.v_rmse = std::sqrt(e.v_rmse / samples);
  e.tilt_rmse = std::sqrt(e.tilt_rmse / samples);
  e.z_rmse = std::sqrt(e.z_rmse / samples);
  {
    const hardware::RobotReading g = robot.read();
    e.xy_drift = (ekf.position() - g.base_pose.head<3>()).head<2>().norm();
    const Matrix3 R = Quaternion(g.base_pose[6], g.base_pose[3], g.base_pose[4], g.base_pose[5]).toRotationMatrix();
    const Matrix3 dR = ekf.rotation() * R.transpose();
    e.yaw_drift = std::abs(std::atan2(dR(1, 0), dR(0, 0)));
  }
  if (FILE* f = std::fopen(csv.c_str(), "w")) {
    std::fprintf(f, "t,vx,vy,vz,vx_est,vy_est,vz_est,roll,pitch,roll_est,pitch_est,z,z_est,xy_drift,yaw_drift,"
                    "mahalanobis2_l,sole_motion_l,sole_motion_r\n");
    for (const auto& row : log) {
      for (std::size_t c = 0; c < row.size(); ++c) std::fprintf(f, c ? ",%.7g" : "%.4f", double(row[c]));
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  std::printf("[ %-13s] v RMSE %.4f m/s (max %.4f), roll/pitch RMSE %.3f deg (max %.3f), z RMSE %.2f mm (max %.2f), "
              "xy drift %.2f mm, yaw drift %.3f deg after %.0f s; %d rejected foot updates, %d without contact; true sole centres "
              "moved up to %.1f mm; csv %s\n",
              imu_model == sim::ImuModel::Integrated ? "integrated" : "instantaneous", e.v_rmse, e.v_max,
              e.tilt_rmse * kDeg, e.tilt_max * kDeg, e.z_rmse * 1e3, e.z_max * 1e3, e.xy_drift * 1e3,
              e.yaw_drift * kDeg, T, e.rejected, e.no_contact, e.sole_motion * 1e3, csv.c_str());
  return e;
}

// Targets: base velocity RMSE ≤ 0.05 m/s, roll / pitch RMSE ≤ 0.5 deg, height RMSE ≤ 1 cm. Measured
// (6 s, two 10 N·s pushes; Release, seed 1): integrated IMU v 0.0036 m/s, roll/pitch 0.11 deg, z
// 1.6 mm, yaw drift 0.37 deg; instantaneous IMU v 0.0037 m/s, 0.11 deg, 1.6 mm, 0.42 deg. The
// bounds below sit at 4-8x of these. The right foot lifts for ~0.2 s after the coronal push (184 foot updates
// without contact): with the contact flag forced on instead, the yaw drifted by 11 deg.
void expectWithinBounds(const MujocoErrors& e) {
  ASSERT_FALSE(e.fell);
  EXPECT_EQ(e.not_ok, 0);
  EXPECT_GT(e.no_contact, 50);
  EXPECT_LT(e.v_rmse, 0.02);
  EXPECT_LT(e.tilt_rmse * kDeg, 0.5);
  EXPECT_LT(e.z_rmse, 0.01);
  EXPECT_LT(e.yaw_drift * kDeg, 1.0);  // unobservable: drifts with the gyro-bias error; measured 0.37 / 0.42 deg
  EXPECT_LT(e.xy_drift, 0.01);         // unobservable
}

TEST(EstimationMujoco, StandingWithPushesIntegratedImu) {
  expectWithinBounds(
      runStandingWithPushes(sim::ImuModel::Integrated, std::string(SPWBC_BINARY_DIR) + "/estimation_mujoco_integrated.csv"));
}

TEST(EstimationMujoco, StandingWithPushesInstantaneousImu) {
  expectWithinBounds(runStandingWithPushes(sim::ImuModel::Instantaneous,
                                           std::string(SPWBC_BINARY_DIR) + "/estimation_mujoco_instantaneous.csv"));
}

}  // namespace
}  // namespace spwbc::estimation
