// The hardware-interface layer without a simulator: the RobotInterface concept, reading checks,
// the safety supervisor (safe mode on stale, out-of-range and NaN input), the drive law, and the
// state update (passive ankle joints from the motor angles) against SPIK-generated states.
#include <gtest/gtest.h>

#include <spwbc/hardware/hardware.hpp>
#include <spwbc/robots/biped_hardware.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "test_utils.hpp"

namespace spwbc::hardware {
namespace {

using robots::BipedTree;
constexpr int NA = kBipedNumActuated;
constexpr Scalar kNaN = std::numeric_limits<Scalar>::quiet_NaN();
constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

// --- The concept --------------------------------------------------------------------------------

/// A minimal backend: a robot that never moves (shows what the concept needs).
struct FrozenRobot {
  static constexpr int kNumActuated = NA;
  RobotReading r;
  JointCommand last;
  RobotReading read() {
    r.time += 0.001;
    return r;
  }
  void write(const JointCommand& c) { last = c; }
  Scalar period() const { return 0.001; }
};
struct NoWrite {
  static constexpr int kNumActuated = NA;
  RobotReading read() { return {}; }
  Scalar period() const { return 0.001; }
};
struct WrongSize {
  static constexpr int kNumActuated = 3;
  RobotReading read() { return {}; }  // 12 joints, not 3
  void write(const JointCommandT<3>&) {}
  Scalar period() const { return 0.001; }
};
static_assert(RobotInterface<FrozenRobot>);
static_assert(!RobotInterface<NoWrite>);
static_assert(!RobotInterface<WrongSize>);
static_assert(!RobotInterface<int>);

TEST(RobotInterface, ActuatedOrderIsTheTreesActuatedV) {
  const auto model = robots::makeBipedModel();
  const char* expected[NA] = {"l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_motor_a", "l_motor_b",
                              "r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_motor_a", "r_motor_b"};
  for (int i = 0; i < NA; ++i) {
    const int b = actuated_body<BipedTree>[std::size_t(i)];
    EXPECT_STREQ(model.names[std::size_t(b)], expected[i]);
    EXPECT_EQ(BipedTree::idx_v[std::size_t(b)], BipedTree::actuated_v[std::size_t(i)]);
    EXPECT_EQ(BipedTree::idx_q[std::size_t(b)], actuated_q<BipedTree>[std::size_t(i)]);
  }
  const auto lim = actuatedLimits(model);
  EXPECT_EQ(lim.effort[3], 200);
  EXPECT_EQ(lim.effort[4], 60);
  EXPECT_EQ(lim.q_min[3], 0.0);
  EXPECT_EQ(lim.q_max[2], 0.6);
}

// --- Reading checks -----------------------------------------------------------------------------

RobotReading validReading(Scalar t = 0.0) {
  RobotReading r;
  r.time = t;
  r.q_act.setZero();
  r.q_act[3] = r.q_act[9] = 0.3;  // knees bent a little (limits 0…2.3)
  r.v_act.setConstant(0.1);
  r.imu.acc = Vector3(0, 0, 9.81);
  r.has_ground_truth = true;
  r.base_pose << 0, 0, 1.0, 0, 0, 0, 1;
  return r;
}

class ReadingChecks : public ::testing::Test {
 protected:
  const robots::BipedModel model = robots::makeBipedModel();
  const ReadingLimits<NA> limits = readingLimits(model);
};

TEST_F(ReadingChecks, ValidReadingPasses) { EXPECT_TRUE(checkReading(validReading(), limits).ok()); }

TEST_F(ReadingChecks, NonFiniteAnywhereIsRejected) {
  for (int field = 0; field < 8; ++field) {
    for (Scalar bad : {kNaN, kInf, -kInf}) {
      RobotReading r = validReading();
      switch (field) {
        case 0: r.time = bad; break;
        case 1: r.q_act[5] = bad; break;
        case 2: r.v_act[11] = bad; break;
        case 3: r.imu.quat.x() = bad; break;
        case 4: r.imu.gyro[1] = bad; break;
        case 5: r.imu.acc[2] = bad; break;
        case 6: r.base_pose[2] = bad; break;
        case 7: r.base_twist[4] = bad; break;
      }
      const ReadingCheck c = checkReading(r, limits);
      EXPECT_EQ(c.status, ReadingStatus::NonFinite) << "field " << field << " value " << bad;
      if (field == 1) {
        EXPECT_EQ(c.joint, 5);
      }
      if (field == 2) {
        EXPECT_EQ(c.joint, 11);
      }
    }
  }
  // Ground truth not flagged: its contents are not looked at.
  RobotReading r = validReading();
  r.has_ground_truth = false;
  r.base_pose[0] = kNaN;
  EXPECT_TRUE(checkReading(r, limits).ok());
}

TEST_F(ReadingChecks, PositionLimitsWithMargin) {
  RobotReading r = validReading();
  r.q_act[3] = -0.04;  // knee 0.04 below its lower limit 0: within the 0.05 margin
  EXPECT_TRUE(checkReading(r, limits).ok());
  r.q_act[3] = -0.06;
  ReadingCheck c = checkReading(r, limits);
  EXPECT_EQ(c.status, ReadingStatus::PositionOutOfRange);
  EXPECT_EQ(c.joint, 3);
  r = validReading();
  r.q_act[10] = 1.5 + 0.051;  // r_motor_a upper limit 1.5
  c = checkReading(r, limits);
  EXPECT_EQ(c.status, ReadingStatus::PositionOutOfRange);
  EXPECT_EQ(c.joint, 10);
  EXPECT_STREQ(to_string(c.status), "position-out-of-range");
}

TEST_F(ReadingChecks, VelocityLimitsWithScale) {
  RobotReading r = validReading();
  r.v_act[0] = -1.49 * 12;  // hip yaw limit 12 rad/s, scale 1.5
  EXPECT_TRUE(checkReading(r, limits).ok());
  r.v_act[0] = -1.51 * 12;
  const ReadingCheck c = checkReading(r, limits);
  EXPECT_EQ(c.status, ReadingStatus::VelocityOutOfRange);
  EXPECT_EQ(c.joint, 0);
}

TEST_F(ReadingChecks, QuaternionNorm) {
  RobotReading r = validReading();
  r.imu.quat.coeffs() << 0, 0, 0, 1.01;
  EXPECT_EQ(checkReading(r, limits).status, ReadingStatus::BadQuaternion);
  r = validReading();
  r.base_pose.tail<4>().setZero();
  EXPECT_EQ(checkReading(r, limits).status, ReadingStatus::BadQuaternion);
}

TEST_F(ReadingChecks, MonitorDetectsStaleAndBackwardsTime) {
  ReadingMonitor<NA> mon(limits);
  ASSERT_EQ(limits.max_stale_ticks, 3);
  EXPECT_TRUE(mon.check(validReading(0.000)).ok());
  EXPECT_TRUE(mon.check(validReading(0.001)).ok());
  // The same time stamp: tolerated max_stale_ticks times, then stale.
  for (int k = 1; k <= 3; ++k) {
    EXPECT_TRUE(mon.check(validReading(0.001)).ok()) << k;
    EXPECT_EQ(mon.staleTicks(), k);
  }
  EXPECT_EQ(mon.check(validReading(0.001)).status, ReadingStatus::Stale);
  EXPECT_EQ(mon.check(validReading(0.001)).status, ReadingStatus::Stale);
  EXPECT_TRUE(mon.check(validReading(0.002)).ok());  // advancing again
  EXPECT_EQ(mon.staleTicks(), 0);
  EXPECT_EQ(mon.check(validReading(0.0015)).status, ReadingStatus::TimeWentBackwards);
  mon.reset();
  EXPECT_TRUE(mon.check(validReading(0.0)).ok());
}

// --- Safe mode ----------------------------------------------------------------------------------

void expectDamping(const JointCommand& c, const Vec<NA>& damping) {
  EXPECT_TRUE(isValid(c));
  EXPECT_TRUE(c.kp.isZero(0.0));
  EXPECT_TRUE(c.tau_ff.isZero(0.0));
  EXPECT_TRUE(c.v_des.isZero(0.0));
  EXPECT_EQ(c.kd, damping);
}

JointCommand someCommand() {
  JointCommand c;
  c.q_des.setConstant(0.2);
  c.v_des.setConstant(-0.1);
  c.tau_ff.setConstant(5);
  c.kp.setConstant(300);
  c.kd.setConstant(10);
  return c;
}

TEST(SafeMode, DampingCommandIsAlwaysFiniteAndPassive) {
  Vec<NA> d = Vec<NA>::Constant(3.0);
  d[1] = kNaN;
  d[2] = -1;
  d[3] = kInf;
  const JointCommand c = dampingCommand<NA>(d);
  EXPECT_TRUE(isValid(c));
  EXPECT_EQ(c.kd[0], 3.0);
  EXPECT_EQ(c.kd[1], 0.0);
  EXPECT_EQ(c.kd[2], 0.0);
  EXPECT_EQ(c.kd[3], 0.0);
  // Applied by the drive: −kd v, whatever v.
  const Vec<NA> q = Vec<NA>::Constant(0.7), v = Vec<NA>::Constant(2.0), lim = Vec<NA>::Constant(100);
  const Vec<NA> tau = driveTorque(c, q, v, lim);
  EXPECT_EQ(tau[0], -6.0);
  EXPECT_TRUE(tau.allFinite());
}

class Supervisor : public ::testing::Test {
 protected:
  const robots::BipedModel model = robots::makeBipedModel();
  SafetyConfig<NA> cfg = safetyConfig(model, 4.0);
};

TEST_F(Supervisor, PassesValidCommandsThrough) {
  SafetySupervisor<NA> sup(cfg);
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(sup.onReading(validReading(0.001 * k)).ok());
  const JointCommand c = someCommand();
  const JointCommand out = sup.filter(c);
  EXPECT_EQ(out.q_des, c.q_des);
  EXPECT_EQ(out.tau_ff, c.tau_ff);
  EXPECT_EQ(out.kp, c.kp);
  EXPECT_FALSE(sup.engaged());
  EXPECT_EQ(sup.reason(), SafeModeReason::None);
}

TEST_F(Supervisor, EngagesOnStaleReadings) {
  SafetySupervisor<NA> sup(cfg);
  int tick = 0;
  for (; tick < 10; ++tick) sup.onReading(validReading(0.001 * tick));
  const RobotReading frozen = validReading(0.001 * tick);
  int engaged_after = -1;
  for (int k = 0; k < 10; ++k) {
    sup.onReading(frozen);
    const JointCommand out = sup.filter(someCommand());
    if (sup.engaged() && engaged_after < 0) engaged_after = k;
    if (sup.engaged()) expectDamping(out, cfg.damping);
  }
  // First frozen reading is new (advancing); then 3 repeats tolerated; the 5th frozen one is stale.
  EXPECT_EQ(engaged_after, 1 + cfg.limits.max_stale_ticks);
  EXPECT_EQ(sup.reason(), SafeModeReason::InvalidReading);
  EXPECT_EQ(sup.lastReadingFault().status, ReadingStatus::Stale);
  std::printf("[ info     ] stale readings engage safe mode at the %d-th repeated time stamp\n", engaged_after);
}

TEST_F(Supervisor, EngagesOnNaNAndOutOfRangeReadings) {
  for (int which = 0; which < 3; ++which) {
    SafetySupervisor<NA> sup(cfg);
    for (int k = 0; k < 5; ++k) sup.onReading(validReading(0.001 * k));
    RobotReading r = validReading(0.005);
    if (which == 0) r.q_act[7] = kNaN;
    if (which == 1) r.imu.gyro[2] = kNaN;
    if (which == 2) r.q_act[2] = 2.0;  // hip pitch, upper limit 0.6
    const ReadingCheck c = sup.onReading(r);
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(sup.engaged());
    expectDamping(sup.filter(someCommand()), cfg.damping);
    EXPECT_STREQ(to_string(sup.reason()), "invalid-reading");
  }
}

TEST_F(Supervisor, EngagesOnInvalidCommandsAndNeverForwardsNaN) {
  for (int which = 0; which < 4; ++which) {
    SafetySupervisor<NA> sup(cfg);
    sup.onReading(validReading(0.0));
    JointCommand c = someCommand();
    if (which == 0) c.tau_ff[4] = kNaN;
    if (which == 1) c.q_des[0] = kInf;
    if (which == 2) c.kd[9] = -1;
    if (which == 3) c.kp[1] = kNaN;
    const JointCommand out = sup.filter(c);
    EXPECT_TRUE(sup.engaged());
    EXPECT_EQ(sup.reason(), SafeModeReason::InvalidCommand);
    expectDamping(out, cfg.damping);
  }
}

TEST_F(Supervisor, LatchedUntilReleasedAfterEnoughValidTicks) {
  cfg.release_ticks = 50;
  SafetySupervisor<NA> sup(cfg);
  RobotReading bad = validReading(0.0);
  bad.v_act[0] = kNaN;
  sup.onReading(bad);
  ASSERT_TRUE(sup.engaged());
  int k = 1;
  for (; k < 50; ++k) {
    sup.onReading(validReading(0.001 * k));
    EXPECT_FALSE(sup.release()) << k;  // 49 valid ticks are not enough
    expectDamping(sup.filter(someCommand()), cfg.damping);
  }
  sup.onReading(validReading(0.001 * k));
  EXPECT_EQ(sup.validTicks(), 50);
  EXPECT_TRUE(sup.release());
  EXPECT_FALSE(sup.engaged());
  const JointCommand c = someCommand();
  EXPECT_EQ(sup.filter(c).kp, c.kp);
  sup.engage(SafeModeReason::Controller);
  EXPECT_EQ(sup.reason(), SafeModeReason::Controller);
  EXPECT_EQ(sup.engagements(), 2);
}

// --- Drive law ----------------------------------------------------------------------------------

TEST(DriveLaw, PdPlusFeedForwardClamped) {
  EXPECT_DOUBLE_EQ(driveTorque(0.5, 1.0, 2.0, 100, 10, 0.4, 0.5, 150), 2.0 + 100 * 0.1 + 10 * 0.5);
  EXPECT_EQ(driveTorque(1.0, 0, 0, 1000, 0, 0, 0, 150), 150);
  EXPECT_EQ(driveTorque(-1.0, 0, 0, 1000, 0, 0, 0, 150), -150);
  EXPECT_EQ(driveTorque(-1.0, 0, 0, 1000, 0, 0, 0, -150), -150);  // |limit|
  EXPECT_EQ(driveTorque(0, 0, 1e6, 0, 0, 0, 0, kInf), 1e6);       // no clamp
  EXPECT_EQ(driveTorque(kInf, 0, 0, 0, 0, 0, 0, 150), 0);          // 0 · inf = NaN → 0
  EXPECT_EQ(driveTorque(0, 0, kNaN, 0, 0, 0, 0, 150), 0);
  EXPECT_EQ(driveTorque(0, 0, 1, 0, 0, kNaN, 0, 150), 0);
  EXPECT_EQ(driveTorque(0, 0, 1, 0, 0, 0, 0, kNaN), 0);
  const auto model = robots::makeBipedModel();
  const Vec<NA> lim = actuatedLimits(model).effort;
  JointCommand c = someCommand();
  c.kp.setConstant(1e4);
  Vec<NA> q = Vec<NA>::Zero(), v = Vec<NA>::Zero();
  const Vec<NA> tau = driveTorque(c, q, v, lim);
  EXPECT_EQ(tau, lim);  // 5 + 1e4 · 0.2 − 10 · 0.1 clamps at every limit
}

// --- State update -------------------------------------------------------------------------------

class StateUpdate : public ::testing::Test {
 protected:
  void SetUp() override { lm = robots::makeBipedLoopModel(model); }
  /// A closed state with the given ankle pitch / roll (SPIK for the motors), random other joints.
  bool closedState(std::mt19937& rng, Vec<39>& q, Vec<34>& v) {
    std::uniform_real_distribution<Scalar> u(-1, 1);
    q = robots::bipedStandingConfiguration();
    Quaternion base(Eigen::AngleAxisd(0.2 * u(rng), Vector3::UnitZ()) * Eigen::AngleAxisd(0.1 * u(rng), Vector3::UnitX()));
    q.segment<3>(0) += 0.05 * Vector3(u(rng), u(rng), u(rng));
    q.segment<4>(3) = base.coeffs();
    for (int s = 0; s < 2; ++s) {
      const int o = 10 * s;
      q[BipedTree::idx_q[std::size_t(1 + o)]] = 0.3 * u(rng);
      q[BipedTree::idx_q[std::size_t(2 + o)]] = 0.2 * u(rng);
      q[BipedTree::idx_q[std::size_t(3 + o)]] = -0.5 + 0.3 * u(rng);
      q[BipedTree::idx_q[std::size_t(4 + o)]] = 0.8 + 0.4 * u(rng);
    }
    const Scalar pitch[2] = {0.4 * u(rng) - 0.1, 0.4 * u(rng) - 0.1}, roll[2] = {0.3 * u(rng), 0.3 * u(rng)};
    if (!robots::solveBipedAnkleIK(model, data, lm, ld, q, pitch, roll).ok()) return false;
    v = Vec<34>::Zero();
    for (int k = 0; k < 6; ++k) v[k] = u(rng);
    for (int k : BipedTree::serial_v) v[k] = 2 * u(rng);
    const Scalar pr[2] = {v[robots::BipedAnkleIndex::v_pitch(0)], v[robots::BipedAnkleIndex::v_pitch(1)]};
    const Scalar rr[2] = {v[robots::BipedAnkleIndex::v_roll(0)], v[robots::BipedAnkleIndex::v_roll(1)]};
    return robots::solveBipedAnkleIKVelocity(model, data, lm, ld, q, v, pr, rr).ok();
  }
  static RobotReading readingOf(const Vec<39>& q, const Vec<34>& v, Scalar t) {
    RobotReading r;
    r.time = t;
    for (int i = 0; i < NA; ++i) {
      r.q_act[i] = q[actuated_q<BipedTree>[std::size_t(i)]];
      r.v_act[i] = v[BipedTree::actuated_v[std::size_t(i)]];
    }
    r.has_ground_truth = true;
    r.base_pose = q.head<7>();
    r.base_twist = v.head<6>();
    return r;
  }
  const robots::BipedModel model = robots::makeBipedModel();
  robots::BipedLoopModel lm;
  robots::BipedData data;
  robots::BipedLoopData ld;
};

TEST_F(StateUpdate, RecoversAnklePitchRollFromMotorAngles) {
  std::mt19937 rng(test::kSeed);
  test::WorstError wq("state update: ankle pitch/roll error [rad]");
  test::WorstError wv("state update: ankle pitch/roll rate error [rad/s]");
  test::WorstError wphi("state update: loop residual after update [m]");
  int maxIt = 0, n = 0;
  Vec<39> q_est = robots::bipedStandingConfiguration();
  Vec<34> v_est = Vec<34>::Zero();
  for (int s = 0; s < 200; ++s) {
    Vec<39> q;
    Vec<34> v;
    if (!closedState(rng, q, v)) continue;
    ++n;
    // Warm start: the previous sample's estimate (a far jump: cold-ish).
    const StateUpdateResult res = updateBipedState(model, data, lm, ld, readingOf(q, v, 0.001 * s), q_est, v_est);
    ASSERT_TRUE(res.ok()) << to_string(res.status) << " pos " << to_string(res.position.status) << " vel "
                          << to_string(res.velocity.status);
    maxIt = std::max(maxIt, res.position.iterations);
    wphi.add(res.position.residual);
    for (int side = 0; side < 2; ++side) {
      for (int idx : {robots::BipedAnkleIndex::q_pitch(side), robots::BipedAnkleIndex::q_roll(side)})
        wq.add(std::abs(q_est[idx] - q[idx]));
      for (int idx : {robots::BipedAnkleIndex::v_pitch(side), robots::BipedAnkleIndex::v_roll(side)})
        wv.add(std::abs(v_est[idx] - v[idx]));
    }
    EXPECT_LT((q_est.head<7>() - q.head<7>()).cwiseAbs().maxCoeff(), 1e-15);  // quaternion renormalised
    EXPECT_EQ(v_est.head<6>(), v.head<6>());
  }
  EXPECT_GT(n, 150);
  EXPECT_LT(wq.value(), 1e-9);
  EXPECT_LT(wv.value(), 1e-8);
  std::printf("[ info     ] %d samples, max %d Newton iterations from the previous sample's state\n", n, maxIt);
}

TEST_F(StateUpdate, WarmStartAtControlRateTakesFewIterations) {
  // A slow ankle motion sampled at 1 kHz: the previous tick's state is an excellent warm start.
  Vec<39> q = robots::bipedStandingConfiguration();
  q[BipedTree::idx_q[4]] = q[BipedTree::idx_q[14]] = 0.6;
  q[BipedTree::idx_q[3]] = q[BipedTree::idx_q[13]] = -0.3;
  Vec<39> q_est = q;
  Vec<34> v = Vec<34>::Zero(), v_est = v;
  int maxIt = 0, hist[8] = {};
  test::WorstError wq("state update 1 kHz track: ankle pitch/roll error [rad]");
  for (int k = 0; k < 500; ++k) {
    const Scalar t = 0.001 * k;
    const Scalar pitch[2] = {0.3 * std::sin(2 * t), -0.2 * std::sin(3 * t)}, roll[2] = {0.2 * std::sin(t), 0.1 * std::cos(2 * t)};
    ASSERT_TRUE(robots::solveBipedAnkleIK(model, data, lm, ld, q, pitch, roll).ok());
    const StateUpdateResult res = updateBipedState(model, data, lm, ld, readingOf(q, v, t), q_est, v_est);
    ASSERT_TRUE(res.ok()) << to_string(res.status);
    maxIt = std::max(maxIt, res.position.iterations);
    ++hist[std::min(7, res.position.iterations)];
    for (int s = 0; s < 2; ++s) {
      wq.add(std::abs(q_est[robots::BipedAnkleIndex::q_pitch(s)] - pitch[s]));
      wq.add(std::abs(q_est[robots::BipedAnkleIndex::q_roll(s)] - roll[s]));
    }
  }
  EXPECT_LE(maxIt, 4);
  EXPECT_LT(wq.value(), 1e-9);
  std::printf("[ info     ] 1 kHz tracking: at most %d Newton iterations per tick; ticks with 0/1/2/3/4: %d/%d/%d/%d/%d\n",
              maxIt, hist[0], hist[1], hist[2], hist[3], hist[4]);
}

TEST_F(StateUpdate, FailureKeepsPreviousPassiveValuesAndReports) {
  Vec<39> q_est = robots::bipedStandingConfiguration();
  Vec<34> v_est = Vec<34>::Constant(0.01);
  Vec<39> q_true = q_est;
  RobotReading r = readingOf(q_true, v_est, 0.0);
  // Motor angles that no ankle configuration within the joint limits realises.
  r.q_act[4] = 1.4;
  r.q_act[5] = -1.4;
  const Vec<39> q_prev = q_est;
  const Vec<34> v_prev = v_est;
  const StateUpdateResult res = updateBipedState(model, data, lm, ld, r, q_est, v_est);
  EXPECT_EQ(res.status, StateUpdateStatus::PositionSolverFailed) << to_string(res.status);
  for (int k : robots::BipedLoops::forward_v) {
    const int b = BipedTree::bodyOfV(k);
    const int iq = BipedTree::idx_q[std::size_t(b)], nq = BipedTree::nqs[std::size_t(b)];
    EXPECT_EQ(q_est.segment(iq, nq), q_prev.segment(iq, nq));
    EXPECT_EQ(v_est[k], v_prev[k]);
  }
  EXPECT_EQ(q_est[actuated_q<BipedTree>[4]], 1.4);  // the measured part is updated
  std::printf("[ info     ] unreachable motor angles: %s (%s, |phi| %.3e)\n", to_string(res.status),
              to_string(res.position.status), res.position.residual);

  // Non-finite reading: nothing changes.
  const Vec<39> q_before = q_est;
  r = readingOf(q_true, v_est, 0.0);
  r.v_act[2] = kNaN;
  EXPECT_EQ(updateBipedState(model, data, lm, ld, r, q_est, v_est).status, StateUpdateStatus::InvalidReading);
  EXPECT_EQ(q_est, q_before);

  // No ground truth: base kept, the rest updated.
  r = readingOf(q_true, Vec<34>::Zero(), 0.0);
  r.has_ground_truth = false;
  r.base_pose[0] = 5;
  Vec<39> q2 = q_true;
  q2[0] = -3;
  Vec<34> v2 = Vec<34>::Zero();
  EXPECT_EQ(updateBipedState(model, data, lm, ld, r, q2, v2).status, StateUpdateStatus::NoGroundTruth);
  EXPECT_EQ(q2[0], -3);
  StateUpdateOptions opt;
  opt.base_from_ground_truth = false;  // the caller's estimator owns the base
  EXPECT_EQ(updateBipedState(model, data, lm, ld, r, q2, v2, opt).status, StateUpdateStatus::Ok);
  EXPECT_EQ(q2[0], -3);
}

}  // namespace
}  // namespace spwbc::hardware
