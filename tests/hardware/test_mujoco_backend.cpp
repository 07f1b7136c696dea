// The MuJoCo backend (examples/sim/mujoco_backend.hpp) on models/biped.xml:
//   - read() equals what MuJoCo holds (named joints, converted to spwbc conventions);
//   - write() + substep()/step() put exactly the drive-law torque into d->ctrl / qfrc_actuator;
//   - the state update's passive joints (loop forward solver) agree with MuJoCo's passive qpos, to
//     the level of the <connect> constraint violation;
//   - a 2 s closed-loop standing run (joint PD to the stand pose through the full read → check →
//     state update → command → supervisor → write → step pipeline) stays up within torque limits;
//   - safe mode engages in the loop on stale (frozen) and NaN readings, and the drives then apply
//     exactly the damping torque;
//   - pushes deliver the requested impulse;
//   - motors are found by the joint they drive (any name, order, gear), refused ones named;
//   - the same template on the humanoid (models/humanoid.xml): loads its stand keyframe, and a
//     joint-PD hold through hardware::updateState on its loop set stays up with the loops closed.
#include <gtest/gtest.h>

#include <mujoco_backend.hpp>
#include <spwbc/hardware/hardware.hpp>
#include <spwbc/robots/biped_hardware.hpp>
#include <spwbc/robots/humanoid_loops.hpp>

#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_utils.hpp"

namespace spwbc::sim {
namespace {

using hardware::JointCommand;
using hardware::RobotReading;
using robots::BipedAnkleIndex;
using robots::BipedTree;
using test::WorstError;
constexpr int NA = hardware::kBipedNumActuated;
constexpr int NQ = BipedTree::NQ, NV = BipedTree::NV;

std::string str(const Vector3& x) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.6g, %.6g, %.6g)", x[0], x[1], x[2]);
  return buf;
}

std::string modelPath() { return std::string(SPWBC_SOURCE_DIR) + "/models/biped.xml"; }

/// Joint PD to the stand pose (all joint angles zero) on the 12 actuated joints, plus optional
/// ankle-motor offsets (to move the ankles) — the test's stand-in for the WBC.
JointCommand standCommand(const Vec<NA>& q_offset = Vec<NA>::Zero()) {
  JointCommand c;
  c.q_des = q_offset;
  for (int i = 0; i < NA; ++i) {
    const bool motor = (i % 6) >= 4;  // l/r motor_a, motor_b
    c.kp[i] = motor ? 300.0 : 800.0;
    c.kd[i] = motor ? 3.0 : 20.0;
  }
  return c;
}

class Backend : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(robot.ok()) << robot.error();
    m = robot.mjModelPtr();
    d = robot.mjDataPtr();
  }
  MujocoBackend robot{modelPath()};
  const robots::BipedModel model = robots::makeBipedModel();
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

TEST_F(Backend, SatisfiesTheConceptAndLoadsTheStandKeyframe) {
  static_assert(hardware::RobotInterface<MujocoBackend>);
  EXPECT_EQ(robot.period(), 0.001);
  EXPECT_EQ(robot.substeps(), 2);
  EXPECT_EQ(m->opt.timestep, 0.0005);
  const int key = mj_name2id(m, mjOBJ_KEY, "stand");
  for (int k = 0; k < m->nq; ++k) EXPECT_EQ(d->qpos[k], m->key_qpos[key * m->nq + k]);
  EXPECT_EQ(robot.time(), 0.0);
  MujocoBackend bad("/nonexistent.xml");
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(bad.error().empty());
}

TEST_F(Backend, ReadEqualsWhatMujocoHolds) {
  // Move the robot around: a push and a command, so that every velocity is non-zero.
  robot.write(standCommand());
  robot.applyImpulse(0, Vector3(8, -5, 3), 0.02);
  for (int k = 0; k < 60; ++k) robot.step();
  const RobotReading r = robot.read();
  EXPECT_EQ(r.time, d->time);
  EXPECT_NEAR(r.time, 0.060, 1e-12);
  for (int i = 0; i < NA; ++i) {
    const char* name = model.names[std::size_t(hardware::actuated_body<BipedTree>[std::size_t(i)])];
    const int j = mj_name2id(m, mjOBJ_JOINT, name);
    ASSERT_GE(j, 0) << name;
    EXPECT_EQ(r.q_act[i], d->qpos[m->jnt_qposadr[j]]) << name;
    EXPECT_EQ(r.v_act[i], d->qvel[m->jnt_dofadr[j]]) << name;
  }
  // Ground truth of the base: free joint [p; w x y z], qvel [ṗ_world; ω_body].
  const int jp = mj_name2id(m, mjOBJ_JOINT, "pelvis");
  const mjtNum* qp = d->qpos + m->jnt_qposadr[jp];
  const mjtNum* qv = d->qvel + m->jnt_dofadr[jp];
  ASSERT_TRUE(r.has_ground_truth);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.base_pose[k], qp[k]);
  EXPECT_EQ(r.base_pose[6], qp[3]);  // w
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.base_pose[3 + k], qp[4 + k]);
  const Matrix3 R = Quaternion(qp[3], qp[4], qp[5], qp[6]).normalized().toRotationMatrix();
  const Vector3 pdot(qv[0], qv[1], qv[2]), omega(qv[3], qv[4], qv[5]);
  EXPECT_EQ(r.base_twist.head<3>(), omega);
  EXPECT_LT((R * r.base_twist.tail<3>() - pdot).norm(), 1e-14);
  EXPECT_GT(pdot.norm(), 0.01);
  EXPECT_GT(omega.norm(), 0.01);
  // The body frame's orientation, also in MuJoCo's xquat / xmat.
  const int bp = mj_name2id(m, mjOBJ_BODY, "pelvis");
  const Quaternion xq(d->xquat[4 * bp], d->xquat[4 * bp + 1], d->xquat[4 * bp + 2], d->xquat[4 * bp + 3]);
  EXPECT_LT(r.imu.quat.angularDistance(xq), 1e-12);
  EXPECT_EQ(r.imu.gyro, omega);
  // Specific force at the pelvis origin, body frame: Rᵀ (p̈ − g), p̈ = the free joint's qacc (the
  // qacc of the forward pass at the current state that produced the reading).
  const Vector3 pddot(d->qacc[m->jnt_dofadr[jp]], d->qacc[m->jnt_dofadr[jp] + 1], d->qacc[m->jnt_dofadr[jp] + 2]);
  const Vector3 g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  const Vector3 acc_ref = R.transpose() * (pddot - g);
  EXPECT_LT((r.imu.acc - acc_ref).norm(), 1e-9 * std::max(1.0, acc_ref.norm())) << r.imu.acc.transpose() << " vs "
                                                                                  << acc_ref.transpose();
  std::printf("[ info     ] IMU acc %s (ref %s) m/s^2\n", str(r.imu.acc).c_str(), str(acc_ref).c_str());
  // trueState agrees with the reading.
  Vec<NQ> q;
  Vec<NV> v;
  robot.trueState(q, v);
  EXPECT_EQ(q.head<7>(), r.base_pose);
  EXPECT_EQ(v.head<6>(), r.base_twist);
  for (int i = 0; i < NA; ++i) EXPECT_EQ(q[hardware::actuated_q<BipedTree>[std::size_t(i)]], r.q_act[i]);
}

TEST_F(Backend, WriteAndStepApplyExactlyTheDriveLawTorque) {
  JointCommand c = standCommand();
  for (int i = 0; i < NA; ++i) {
    c.q_des[i] = 0.01 * (i + 1);
    c.v_des[i] = -0.02 * i;
    c.tau_ff[i] = 1.5 - 0.25 * i;
  }
  c.kp[3] = 1e6;  // the left knee saturates at +200
  c.q_des[3] = 0.5;
  c.kp[9] = 1e6;  // the right knee too
  robot.write(c);
  const Vec<NA> effort = hardware::actuatedLimits(model).effort;
  WorstError w("drive law torque vs d->ctrl / qfrc_actuator [N m]");
  int saturated = 0;
  for (int s = 0; s < 40; ++s) {
    Vec<NA> qa, va;
    for (int i = 0; i < NA; ++i) {
      const int b = hardware::actuated_body<BipedTree>[std::size_t(i)];
      qa[i] = d->qpos[robot.qposAdr(b)];
      va[i] = d->qvel[robot.dofAdr(b)];
    }
    const Vec<NA> tau = hardware::driveTorque(c, qa, va, effort);
    robot.substep();
    std::vector<bool> actuated_dof(std::size_t(m->nv), false);
    for (int i = 0; i < NA; ++i) {
      const int b = hardware::actuated_body<BipedTree>[std::size_t(i)];
      const int a = robot.actuatorId(i);
      EXPECT_EQ(m->actuator_trnid[2 * a], mj_name2id(m, mjOBJ_JOINT, model.names[std::size_t(b)]));
      EXPECT_EQ(d->ctrl[a], tau[i]) << i;
      EXPECT_EQ(d->qfrc_actuator[robot.dofAdr(b)], tau[i]) << i;
      EXPECT_EQ(robot.lastTorque()[i], tau[i]);
      EXPECT_LE(std::abs(tau[i]), effort[i]);
      w.add(std::abs(d->qfrc_actuator[robot.dofAdr(b)] - tau[i]));
      saturated += std::abs(tau[i]) == effort[i];
      actuated_dof[std::size_t(robot.dofAdr(b))] = true;
    }
    for (int k = 0; k < m->nv; ++k) {
      if (!actuated_dof[std::size_t(k)]) {
        EXPECT_EQ(d->qfrc_actuator[k], 0.0) << "dof " << k;
      }
    }
  }
  EXPECT_GE(saturated, 40);  // the knee at least
  EXPECT_EQ(w.value(), 0.0);

  // step() = substeps() × (mj_step1, drive law → ctrl, mj_step2), then a forward pass for the
  // reading: replicated by hand on a copy of the data, bit for bit.
  mjData* ref = mj_copyData(nullptr, m, d);
  robot.step();
  for (int s = 0; s < 2; ++s) {
    mj_step1(m, ref);
    for (int i = 0; i < NA; ++i) {
      const int b = hardware::actuated_body<BipedTree>[std::size_t(i)];
      ref->ctrl[robot.actuatorId(i)] = hardware::driveTorque(c.q_des[i], c.v_des[i], c.tau_ff[i], c.kp[i], c.kd[i],
                                                             ref->qpos[robot.qposAdr(b)], ref->qvel[robot.dofAdr(b)], effort[i]);
    }
    mj_step2(m, ref);
  }
  EXPECT_EQ(d->time, ref->time);
  for (int k = 0; k < m->nq; ++k) EXPECT_EQ(d->qpos[k], ref->qpos[k]) << k;
  for (int k = 0; k < m->nv; ++k) EXPECT_EQ(d->qvel[k], ref->qvel[k]) << k;
  mj_deleteData(ref);
}

/// Runs the full pipeline for `ticks` control periods. Returns false on a state-update failure.
struct LoopStats {
  Scalar min_height = 1e9, max_height = -1e9, max_tau_ratio = 0, max_pd_ratio = 0;
  Scalar max_pitch_roll_err = 0, max_rod_dir_err = 0, max_pitch_roll_rate_err = 0, max_violation = 0;
  Scalar max_update_us = 0, mean_update_us = 0;
  int max_iterations = 0, updates = 0, failures = 0;
};

class ClosedLoop : public Backend {
 protected:
  void SetUp() override {
    Backend::SetUp();
    lm = robots::makeBipedLoopModel(model);
    q_est = robots::bipedStandingConfiguration();
    v_est.setZero();
  }
  /// Largest <connect> violation MuJoCo reports (efc_pos of the equality rows) [m].
  Scalar connectViolation() const {
    Scalar e = 0;
    for (int k = 0; k < d->nefc; ++k)
      if (d->efc_type[k] == mjCNSTR_EQUALITY) e = std::max(e, std::abs(d->efc_pos[k]));
    return e;
  }
  void compareWithTruth(LoopStats& st) {
    Vec<NQ> q;
    Vec<NV> v;
    robot.trueState(q, v);
    for (int s = 0; s < 2; ++s) {
      st.max_pitch_roll_err = std::max({st.max_pitch_roll_err, std::abs(q_est[BipedAnkleIndex::q_pitch(s)] - q[BipedAnkleIndex::q_pitch(s)]),
                                        std::abs(q_est[BipedAnkleIndex::q_roll(s)] - q[BipedAnkleIndex::q_roll(s)])});
      st.max_pitch_roll_rate_err =
          std::max({st.max_pitch_roll_rate_err, std::abs(v_est[BipedAnkleIndex::v_pitch(s)] - v[BipedAnkleIndex::v_pitch(s)]),
                    std::abs(v_est[BipedAnkleIndex::v_roll(s)] - v[BipedAnkleIndex::v_roll(s)])});
      // The rods' ball joints: their axis (the spin about it is free in both and not observable
      // from the motors; the solver picks minimum-norm, MuJoCo integrates it).
      for (int rod : {robots::BipedBodies::rod_a[s], robots::BipedBodies::rod_b[s]}) {
        const int iq = BipedTree::idx_q[std::size_t(rod)];
        const Quaternion qe(q_est.segment<4>(iq)), qt(q.segment<4>(iq));
        const Vector3 ae = qe.normalized() * Vector3::UnitZ(), at = qt.normalized() * Vector3::UnitZ();
        st.max_rod_dir_err = std::max(st.max_rod_dir_err, std::acos(std::min(1.0, ae.dot(at))));
      }
    }
    st.max_violation = std::max(st.max_violation, connectViolation());
  }
  /// One control tick through the pipeline; returns the command sent.
  JointCommand tick(hardware::SafetySupervisor<NA>& sup, const JointCommand& desired, LoopStats& st, bool compare) {
    const RobotReading r = robot.read();
    const hardware::ReadingCheck c = sup.onReading(r);
    if (c.ok() && !sup.engaged()) {
      const auto t0 = std::chrono::steady_clock::now();
      const hardware::StateUpdateResult res = hardware::updateBipedState(model, data, lm, ld, r, q_est, v_est);
      const Scalar us = std::chrono::duration<Scalar, std::micro>(std::chrono::steady_clock::now() - t0).count();
      st.max_update_us = std::max(st.max_update_us, us);
      st.mean_update_us += us;
      ++st.updates;
      if (!res.ok()) {
        ++st.failures;
        sup.engage(hardware::SafeModeReason::StateUpdate);
      }
      st.max_iterations = std::max(st.max_iterations, res.position.iterations);
      if (compare) compareWithTruth(st);
    }
    const JointCommand out = sup.filter(desired);
    robot.write(out);
    robot.step();
    const int jp = mj_name2id(m, mjOBJ_JOINT, "pelvis");
    const Scalar z = d->qpos[m->jnt_qposadr[jp] + 2];
    st.min_height = std::min(st.min_height, z);
    st.max_height = std::max(st.max_height, z);
    const Vec<NA> effort = robot.effortLimits();
    for (int i = 0; i < NA; ++i) {
      const int b = hardware::actuated_body<BipedTree>[std::size_t(i)];
      st.max_tau_ratio = std::max(st.max_tau_ratio, std::abs(d->qfrc_actuator[robot.dofAdr(b)]) / effort[i]);
      // The unclamped PD demand of the last substep (the law's input state is the pre-step one; use
      // the torque actually applied and whether it sat at the limit).
      st.max_pd_ratio = std::max(st.max_pd_ratio, std::abs(robot.lastTorque()[i]) / effort[i]);
    }
    return out;
  }
  robots::BipedLoopModel lm;
  robots::BipedData data;
  robots::BipedLoopData ld;
  Vec<NQ> q_est;
  Vec<NV> v_est;
};

TEST_F(ClosedLoop, StandingTwoSecondsStaysUpWithinTorqueLimits) {
  hardware::SafetySupervisor<NA> sup(hardware::safetyConfig(model));
  const JointCommand cmd = standCommand();
  LoopStats st;
  const Scalar z0 = robot.read().base_pose[2];
  for (int k = 0; k < 2000; ++k) tick(sup, cmd, st, k % 10 == 0);
  const RobotReading r = robot.read();
  std::printf("[ info     ] standing 2 s: pelvis z0 %.4f, min %.4f, max %.4f m; max |tau|/limit %.3f; "
              "state update max %d Newton it., %.1f us mean, %.1f us max\n",
              z0, st.min_height, st.max_height, st.max_tau_ratio, st.max_iterations, st.mean_update_us / st.updates,
              st.max_update_us);
  std::printf("[ info     ] standing 2 s: final base xy (%.4f, %.4f), tilt %.4f rad\n", r.base_pose[0], r.base_pose[1],
              2 * std::asin(std::min(1.0, Quaternion(r.base_pose.tail<4>()).vec().head<2>().norm())));
  EXPECT_FALSE(sup.engaged()) << to_string(sup.reason()) << " " << to_string(sup.lastReadingFault().status);
  EXPECT_EQ(st.failures, 0);
  EXPECT_NEAR(robot.time(), 2.0, 1e-9);
  EXPECT_GT(st.min_height, z0 - 0.03);
  EXPECT_LT(st.max_height, z0 + 0.03);
  EXPECT_LE(st.max_tau_ratio, 1.0);
  EXPECT_LT(st.max_pd_ratio, 1.0);  // the PD never even saturated
  EXPECT_LT(std::abs(r.base_pose[0]), 0.05);
  EXPECT_LT(std::abs(r.base_pose[1]), 0.05);
}

TEST_F(ClosedLoop, PassiveJointsAgreeWithMujocoToTheConstraintViolation) {
  hardware::SafetySupervisor<NA> sup(hardware::safetyConfig(model));
  LoopStats st;
  // Stand, move the ankle motors sinusoidally (ankle pitch and roll follow through the rods) and
  // push the pelvis: the passive joints move, and MuJoCo's <connect> rows are loaded.
  robot.applyImpulse(0, Vector3(4, 3, 0), 0.02);
  for (int k = 0; k < 1500; ++k) {
    const Scalar t = 0.001 * k;
    Vec<NA> off = Vec<NA>::Zero();
    off[4] = 0.05 * std::sin(2 * M_PI * 1.0 * t);
    off[5] = 0.04 * std::sin(2 * M_PI * 1.5 * t);
    off[10] = -0.04 * std::sin(2 * M_PI * 0.7 * t);
    off[11] = 0.03 * std::sin(2 * M_PI * 1.2 * t);
    tick(sup, standCommand(off), st, true);
  }
  Vec<NQ> q;
  Vec<NV> v;
  robot.trueState(q, v);
  std::printf("[ info     ] passive joints over 1.5 s (%d updates): max |<connect> violation| %.3e m; "
              "ankle pitch/roll error %.3e rad, rate error %.3e rad/s, rod axis error %.3e rad; final l pitch %.3f roll %.3f\n",
              st.updates, st.max_violation, st.max_pitch_roll_err, st.max_pitch_roll_rate_err, st.max_rod_dir_err,
              q[BipedAnkleIndex::q_pitch(0)], q[BipedAnkleIndex::q_roll(0)]);
  EXPECT_FALSE(sup.engaged()) << to_string(sup.reason());
  EXPECT_EQ(st.failures, 0);
  EXPECT_GT(st.max_violation, 0.0);
  // Pitch/roll error ≈ violation / lever (the 50 mm crank, 35-50 mm attachment offsets).
  EXPECT_LT(st.max_pitch_roll_err, 100 * st.max_violation + 1e-9);
  EXPECT_LT(st.max_rod_dir_err, 100 * st.max_violation + 1e-9);
  EXPECT_LT(st.max_pitch_roll_err, 1e-3);
}

TEST_F(ClosedLoop, SafeModeEngagesOnStaleReadingsAndAppliesDamping) {
  hardware::SafetyConfig<NA> cfg = hardware::safetyConfig(model, 5.0);
  hardware::SafetySupervisor<NA> sup(cfg);
  LoopStats st;
  const JointCommand cmd = standCommand();
  for (int k = 0; k < 200; ++k) tick(sup, cmd, st, false);
  ASSERT_FALSE(sup.engaged());
  robot.setReadingFault(ReadingFault::Freeze);
  int engaged_at = -1;
  for (int k = 0; k < 10; ++k) {
    tick(sup, cmd, st, false);
    if (sup.engaged() && engaged_at < 0) engaged_at = k;
  }
  ASSERT_TRUE(sup.engaged());
  EXPECT_EQ(sup.lastReadingFault().status, hardware::ReadingStatus::Stale);
  EXPECT_EQ(engaged_at, cfg.limits.max_stale_ticks);  // ticks 0..2 repeat tolerated, tick 3 stale
  std::printf("[ info     ] frozen readings: safe mode after %d repeated ticks (%.1f ms)\n", engaged_at + 1,
              1e3 * (engaged_at + 1) * robot.period());
  // The drives now apply exactly −kd v at every substep.
  const JointCommand& sent = robot.command();
  EXPECT_TRUE(sent.kp.isZero(0.0));
  EXPECT_TRUE(sent.tau_ff.isZero(0.0));
  EXPECT_EQ(sent.kd, cfg.damping);
  for (int s = 0; s < 20; ++s) {
    Vec<NA> va;
    for (int i = 0; i < NA; ++i) va[i] = d->qvel[robot.dofAdr(hardware::actuated_body<BipedTree>[std::size_t(i)])];
    robot.substep();
    for (int i = 0; i < NA; ++i) EXPECT_EQ(d->ctrl[robot.actuatorId(i)], -cfg.damping[i] * va[i]);
  }
  // Stays latched even when the readings come back, until enough valid ticks and release().
  robot.setReadingFault(ReadingFault::None);
  for (int k = 0; k < 50; ++k) tick(sup, cmd, st, false);
  EXPECT_TRUE(sup.engaged());
  EXPECT_FALSE(sup.release());
  for (int k = 0; k < 60; ++k) tick(sup, cmd, st, false);
  EXPECT_TRUE(sup.release());
}

TEST_F(ClosedLoop, SafeModeEngagesOnNaNReadingsAndCommandsStayFinite) {
  hardware::SafetySupervisor<NA> sup(hardware::safetyConfig(model, 5.0));
  LoopStats st;
  const JointCommand cmd = standCommand();
  for (int k = 0; k < 100; ++k) tick(sup, cmd, st, false);
  ASSERT_FALSE(sup.engaged());
  robot.setReadingFault(ReadingFault::NaNJoint, 3);
  tick(sup, cmd, st, false);
  EXPECT_TRUE(sup.engaged());  // on the first bad tick
  EXPECT_EQ(sup.lastReadingFault().status, hardware::ReadingStatus::NonFinite);
  EXPECT_EQ(sup.lastReadingFault().joint, 3);
  // A controller that produces NaN from the NaN reading: never reaches the drives.
  JointCommand nan_cmd = cmd;
  nan_cmd.tau_ff.setConstant(std::nan(""));
  for (int k = 0; k < 500; ++k) {
    const JointCommand out = tick(sup, nan_cmd, st, false);
    ASSERT_TRUE(hardware::isValid(out));
    ASSERT_TRUE(robot.lastTorque().allFinite());
  }
  for (int k = 0; k < m->nq; ++k) ASSERT_TRUE(std::isfinite(d->qpos[k]));
  // And a NaN command alone (valid readings) engages too.
  MujocoBackend robot2(modelPath());
  hardware::SafetySupervisor<NA> sup2(hardware::safetyConfig(model));
  sup2.onReading(robot2.read());
  robot2.write(sup2.filter(nan_cmd));
  EXPECT_EQ(sup2.reason(), hardware::SafeModeReason::InvalidCommand);
  robot2.step();
  EXPECT_TRUE(robot2.lastTorque().allFinite());
}

TEST_F(Backend, ImpulseDeliversTheMomentum) {
  EXPECT_DOUBLE_EQ(ballImpulse(2.0, 5.0), 10.0);          // Fig. 7: 2 kg at 5 m/s
  EXPECT_DOUBLE_EQ(ballImpulse(2.0, 5.0, 1.0), 20.0);     // elastic bounce
  EXPECT_NEAR(ballImpulse(5.0, dropSpeed(1.0)), 5.0 * std::sqrt(2 * 9.81), 1e-12);  // Fig. 9
  // Free-floating robot (no gravity, no contact), zero torque: the total linear momentum equals
  // the impulse, wherever on the body it is applied.
  m->opt.disableflags |= mjDSBL_GRAVITY | mjDSBL_CONTACT;
  robot.reset();
  const Vector3 J(10, -4, 2);
  const Vector3 point(0.1, 0.05, 0.4);  // on the torso, body frame: adds angular momentum
  ASSERT_TRUE(robot.applyImpulse(0, J, 0.01));
  ASSERT_TRUE(robot.applyImpulse(0, J, 0.005, &point));
  for (int k = 0; k < 30; ++k) robot.step();
  Vector3 p = Vector3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);  // at the CoM, world axes
    p += m->body_mass[b] * Vector3(vel[3], vel[4], vel[5]);
  }
  std::printf("[ info     ] momentum after 2 x %s N s: %s\n", str(J).c_str(), str(p).c_str());
  // Exact in continuous time; MuJoCo's Euler steps while the robot moves leave O(dt) drift.
  EXPECT_LT((p - 2 * J).norm(), 1e-3 * (2 * J).norm());
  // The pushes are over: no force left in xfrc_applied.
  for (int k = 0; k < 6 * m->nbody; ++k) EXPECT_EQ(d->xfrc_applied[k], 0.0);
  EXPECT_FALSE(robot.applyImpulse(-1, J));
}

// ---------------------------------------------------------------------------------------------
// The humanoid on the same backend template.

TEST(HumanoidBackend, LoadsTheStandKeyframeAndHoldsItThroughTheStateUpdate) {
  using robots::HumanoidBodies;
  using robots::HumanoidTree;
  using T = HumanoidTree;
  constexpr int NAH = T::NV_ACTUATED;
  MujocoHumanoidBackend robot(SPWBC_HUMANOID_MJCF);
  ASSERT_TRUE(robot.ok()) << robot.error();
  EXPECT_EQ(MujocoHumanoidBackend::kNumActuated, 20);
  MujocoBackend wrong(SPWBC_HUMANOID_MJCF);  // the biped's backend refuses the humanoid's MJCF
  EXPECT_FALSE(wrong.ok());
  const auto model = robots::makeHumanoidModel();
  auto data = std::make_unique<robots::HumanoidData>();
  auto ld = std::make_unique<robots::HumanoidLoopData>();
  const auto lm = robots::makeHumanoidLoopModel(model, *data, *ld);
  Vec<T::NQ> stand;
  ASSERT_TRUE(robots::humanoidStandingConfiguration(model, lm, *data, *ld, stand).ok());

  // The keyframe is the stand pose, exactly (the MJCF prints shortest round-trip numbers).
  Vec<T::NQ> q;
  Vec<T::NV> v;
  robot.trueState(q, v);
  EXPECT_EQ(q, stand);
  EXPECT_TRUE(v.isZero(0.0));
  const auto r0 = robot.read();
  for (int i = 0; i < NAH; ++i) EXPECT_EQ(r0.q_act[i], stand[hardware::actuated_q<T>[std::size_t(i)]]) << i;

  // Joint PD to the stand pose on the 20 motors (no gravity compensation) for 1 s, the passive
  // joints estimated each tick by the generic state update on the humanoid's loops.
  hardware::JointCommandFor<T> cmd;
  for (int i = 0; i < NAH; ++i) {
    const int b = hardware::actuated_body<T>[std::size_t(i)];
    const bool ankle = b == HumanoidBodies::motor_a[0] || b == HumanoidBodies::motor_b[0] ||
                       b == HumanoidBodies::motor_a[1] || b == HumanoidBodies::motor_b[1];
    const bool arm = b >= HumanoidBodies::shoulder_pitch[0];
    cmd.q_des[i] = stand[hardware::actuated_q<T>[std::size_t(i)]];
    cmd.kp[i] = ankle ? 300.0 : arm ? 100.0 : 2000.0;
    cmd.kd[i] = ankle ? 3.0 : arm ? 2.0 : 40.0;
  }
  Vec<T::NQ> q_est = stand;
  Vec<T::NV> v_est = Vec<T::NV>::Zero();
  WorstError w_knee("humanoid: estimated vs true knee angle [rad]"), w_viol("humanoid: connect violation [m]");
  int failures = 0;
  Scalar z_min = 1e9, tilt_half = 0;
  auto tiltOf = [](const hardware::RobotReadingT<NAH>& rd) {
    return 2 * std::asin(std::min(1.0, Quaternion(rd.base_pose.tail<4>()).vec().head<2>().norm()));
  };
  for (int k = 0; k < 1000; ++k) {
    const auto r = robot.read();
    if (k == 500) tilt_half = tiltOf(r);
    if (!hardware::updateState(model, *data, lm, *ld, r, q_est, v_est).ok()) ++failures;
    robot.trueState(q, v);
    for (int s = 0; s < 2; ++s) {
      const int iq = T::idx_q[std::size_t(HumanoidBodies::knee[s])];
      w_knee.add(std::abs(q_est[iq] - q[iq]));
    }
    const mjData* d = robot.mjDataPtr();
    for (int e = 0; e < d->nefc; ++e)
      if (d->efc_type[e] == mjCNSTR_EQUALITY) w_viol.add(std::abs(d->efc_pos[e]));
    z_min = std::min(z_min, r.base_pose[2]);
    robot.write(cmd);
    robot.step();
  }
  const auto r = robot.read();
  const Scalar tilt = tiltOf(r);
  std::printf("[ info     ] humanoid hold 1 s: pelvis z %.4f (stand %.4f, min %.4f), tilt %.4f rad (%.4f at 0.5 s)\n",
              r.base_pose[2], stand[2], z_min, tilt, tilt_half);
  EXPECT_NEAR(robot.time(), 1.0, 1e-9);
  EXPECT_EQ(failures, 0);
  // Still standing after 1 s of a plain joint PD (no feed-forward, no balance: the PD's sag under
  // gravity leans the robot slowly; measured 2.4 mm lower, 0.021 rad tilt). A wrong joint or
  // actuator map collapses the robot within 0.1 s.
  EXPECT_GT(z_min, stand[2] - 0.01);
  EXPECT_LT(tilt, 0.1);
  // The knee from the parallelogram's forward solve agrees with MuJoCo's passive knee to the
  // level of MuJoCo's constraint violation divided by the 5 cm crank (violation measured 1.4e-5 m,
  // knee error 3.5e-4 rad at kp 800).
  EXPECT_LT(w_viol.value(), 1e-4);
  EXPECT_LT(w_knee.value(), 3e-3);
}

/// models/biped.xml with its motors renamed ("drive_<k>"), listed in reverse order, with gear 2 and
/// the ctrlrange halved (the same torques), and optionally one motor replaced by `replacement`.
std::string rewrittenBipedXml(const std::string& replacement_of_first = "") {
  std::ifstream in(modelPath());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::regex motor(R"re(<motor name="([a-z_]+)" joint="([a-z_]+)" ctrlrange="-([0-9.]+) ([0-9.]+)"/>)re");
  std::vector<std::string> motors;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), motor); it != std::sregex_iterator(); ++it) {
    const double range = std::stod((*it)[3].str());
    motors.push_back("<motor name=\"drive_" + std::to_string(motors.size()) + "\" joint=\"" + (*it)[2].str() +
                     "\" gear=\"2\" ctrlrange=\"" + std::to_string(-range / 2) + " " + std::to_string(range / 2) + "\"/>");
  }
  if (!replacement_of_first.empty()) motors.front() = replacement_of_first;
  const auto first = xml.find("<motor name="), last = xml.rfind("<motor name=");
  const auto end = xml.find("/>", last) + 2;
  std::string block;
  for (auto it = motors.rbegin(); it != motors.rend(); ++it) block += *it + "\n    ";
  xml.replace(first, end - first, block);
  return xml;
}
std::string writeTemp(const std::string& name, const std::string& xml) {
  const std::string path = std::string(SPWBC_BINARY_DIR) + "/" + name;  // the build tree, never the sources
  std::ofstream(path) << xml;
  return path;
}

// The backend finds each actuated joint's motor by its transmission, not by its name: the biped with
// its motors renamed, reversed and geared 2:1 (ctrlrange halved) moves exactly as the original
// under the same commands and pushes (measured: bitwise equal, 0 of 300 steps differ).
TEST(BackendActuators, FoundByTheirJointWhateverTheirNameOrderAndGear) {
  const std::string path = writeTemp("biped_renamed_motors.test.xml", rewrittenBipedXml());
  MujocoBackend renamed(path);
  std::remove(path.c_str());
  ASSERT_TRUE(renamed.ok()) << renamed.error();
  MujocoBackend original(modelPath());
  ASSERT_TRUE(original.ok()) << original.error();
  const mjModel* mr = renamed.mjModelPtr();
  EXPECT_STREQ(mj_id2name(mr, mjOBJ_ACTUATOR, renamed.actuatorId(0)), "drive_0");
  EXPECT_EQ(renamed.actuatorId(0), mr->nu - 1);  // listed last
  EXPECT_EQ(mr->actuator_gear[6 * renamed.actuatorId(0)], 2.0);
  JointCommand c = standCommand();
  for (int i = 0; i < NA; ++i) c.tau_ff[i] = 2.0 - 0.3 * i;
  WorstError w("renamed vs original: qpos, qvel");
  for (auto* robot : {&renamed, &original}) {
    robot->write(c);
    robot->applyImpulse(0, Vector3(6, -4, 2), 0.02);
  }
  for (int k = 0; k < 300; ++k) {
    renamed.step();
    original.step();
    Vec<NQ> q1, q2;
    Vec<NV> v1, v2;
    renamed.trueState(q1, v1);
    original.trueState(q2, v2);
    w.add(std::max((q1 - q2).cwiseAbs().maxCoeff(), (v1 - v2).cwiseAbs().maxCoeff()));
    for (int i = 0; i < NA; ++i) ASSERT_EQ(renamed.lastTorque()[i], original.lastTorque()[i]) << i;
  }
  EXPECT_LE(w.value(), 1e-12);
}

TEST(BackendActuators, ARefusedActuatorIsNamedInTheError) {
  struct Case {
    std::string first_motor, expected;
  };
  const std::vector<Case> cases = {
      {R"(<position name="servo" joint="l_hip_yaw" kp="100" ctrlrange="-1 1"/>)",
       "actuator servo on joint l_hip_yaw is not a torque motor"},
      {R"(<motor name="weak" joint="l_hip_yaw" ctrlrange="-10 10"/>)",
       "actuator weak on joint l_hip_yaw: its ctrlrange / forcerange limit the torque below the joint's effort limit"},
      {R"(<motor name="elsewhere" joint="l_ankle_pitch" ctrlrange="-150 150"/>)",
       "no MuJoCo actuator drives the actuated joint l_hip_yaw"},
      {R"(<motor name="a" joint="l_hip_yaw" ctrlrange="-150 150"/><motor name="b" joint="l_hip_roll" ctrlrange="-150 150"/>)",
       "two MuJoCo actuators drive joint l_hip_roll"},
  };
  for (const Case& k : cases) {
    const std::string path = writeTemp("biped_bad_motor.test.xml", rewrittenBipedXml(k.first_motor));
    MujocoBackend robot(path);
    std::remove(path.c_str());
    EXPECT_FALSE(robot.ok()) << k.expected;
    EXPECT_NE(robot.error().find(k.expected), std::string::npos) << robot.error();
  }
}

}  // namespace
}  // namespace spwbc::sim
