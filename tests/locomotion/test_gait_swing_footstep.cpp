// Gait schedule (gait.hpp, L1-L4), swing trajectories (swing.hpp, S1-S3) and footholds
// (footstep.hpp, F1-F3) against analytic cases, boundary conditions and finite differences.
#include <gtest/gtest.h>

#include <string>

#include "spwbc/locomotion/footstep.hpp"
#include "spwbc/locomotion/gait.hpp"
#include "spwbc/locomotion/swing.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_gait_swing_footstep {

using namespace spwbc;
using namespace spwbc::locomotion;

namespace {
constexpr Scalar kDt = 1e-3;

/// Runs the schedule for `t` seconds and records the phase sequence (run-length encoded) with the
/// duration of each phase in ms.
std::string runPhases(GaitSchedule& gs, GaitType g, Scalar t, std::vector<int>* durations = nullptr) {
  std::string seq;
  ContactPhase last = gs.phase();
  int len = 0;
  const int n = int(std::lround(t / kDt));
  for (int i = 0; i < n; ++i) {
    const ContactPhase p = gs.update(kDt, g);
    if (p != last) {
      seq += std::string(wbc::to_string(last)) + " ";
      if (durations) durations->push_back(len);
      last = p;
      len = 0;
    }
    ++len;
  }
  return seq;
}
/// Ticks (of `ticks` ahead, per foot) where predictContact (L4) at the start disagrees with what a
/// copy of the schedule then does under a constant walk command.
int predictionMismatches(const GaitSchedule& gs, int ticks) {
  GaitSchedule probe = gs;
  int mismatches = 0;
  for (int i = 1; i <= ticks; ++i) {
    const bool pl = gs.predictContact(0, i * kDt), pr = gs.predictContact(1, i * kDt);
    probe.update(kDt, GaitType::Walk);
    mismatches += (pl != probe.inContact(0)) + (pr != probe.inContact(1));
  }
  return mismatches;
}
}  // namespace

TEST(Gait, TimingTable) {
  const GaitSettings s;
  EXPECT_NEAR(s.walk.doubleSupport(), 0.10, 1e-12);
  EXPECT_NEAR(s.walk.singleSupport(), 0.30, 1e-12);
  EXPECT_NEAR(s.fast_walk.doubleSupport(), 0.06, 1e-12);
  EXPECT_NEAR(s.fast_walk.singleSupport(), 0.24, 1e-12);
  EXPECT_NEAR(s.run.flight(), 0.08, 1e-12);
  EXPECT_NEAR(s.run.singleSupport(), 0.22, 1e-12);
  EXPECT_EQ(s.run.doubleSupport(), 0.0);
}

TEST(Gait, WalkPhaseSequenceAndDurations) {
  GaitSchedule gs;
  gs.reset();
  std::vector<int> d;
  const std::string seq = runPhases(gs, GaitType::Walk, 2.0, &d);
  // from Stand: the start double support (0.3 s) and the timeline's DS (0.1 s), then the right
  // foot lifts first (LS)
  EXPECT_EQ(seq.substr(0, 24), "DS LS DS RS DS LS DS RS ");
  ASSERT_GE(d.size(), 6u);
  // DS 400 ms, then LS 300 ms, DS 100 ms, RS 300 ms, DS 100 ms (the first DS includes the Stand tick)
  EXPECT_NEAR(d[0], 400, 1);
  EXPECT_NEAR(d[1], 300, 1);
  EXPECT_NEAR(d[2], 100, 1);
  EXPECT_NEAR(d[3], 300, 1);
  EXPECT_NEAR(d[4], 100, 1);
}

// The prediction (L4) through the start double support of a gait started from Stand.
TEST(Gait, PredictionThroughTheStartDoubleSupport) {
  GaitSchedule gs;
  gs.reset();
  gs.update(kDt, GaitType::Walk);
  EXPECT_LT(gs.cycleTime(), 0.0);
  EXPECT_NEAR(gs.timeLeft(1), 0.4 - kDt, 1e-9);  // right lift-off after 0.3 + 0.1 s
  EXPECT_LE(predictionMismatches(gs, 1200), 6);  // at most one tick of rounding at each of the 6 events in 1.2 s
}

TEST(Gait, RunHasFlightPhases) {
  GaitSchedule gs;
  gs.reset(GaitType::Run);
  std::vector<int> d;
  const std::string seq = runPhases(gs, GaitType::Run, 1.5, &d);
  EXPECT_NE(seq.find("LS NS RS NS LS"), std::string::npos) << seq;
  EXPECT_EQ(seq.find("DS", 1), std::string::npos) << seq;  // only the zero-length start in Stand
  ASSERT_GE(d.size(), 5u);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_NEAR(d[i], i % 2 ? 220 : 80, 1) << i;  // LS NS RS NS
}

TEST(Gait, SwingPhaseAndTimeToTouchdown) {
  GaitSchedule gs;
  gs.reset(GaitType::Walk);  // cycle starts at a left touchdown; right swings from 0.1 to 0.4 s
  for (int i = 0; i < 250; ++i) gs.update(kDt, GaitType::Walk);
  ASSERT_FALSE(gs.inContact(1));
  EXPECT_NEAR(gs.swingPhase(1), 0.15 / 0.3, 2e-3);
  EXPECT_NEAR(gs.timeToTouchdown(1), 0.15, 2e-3);
  EXPECT_NEAR(gs.timeToTouchdown(0), 0.25 + 0.3, 2e-3);  // lift-off at 0.5, swing 0.3
  // prediction (L4) agrees with what the schedule then does
  EXPECT_LE(predictionMismatches(gs, 600), 4);  // at most one tick of rounding at each of the 4 events
}

TEST(Gait, TransitionsAtCycleBoundary) {
  GaitSchedule gs;
  gs.reset(GaitType::Walk);
  GaitSettings s;
  // the automatic selection with hysteresis
  EXPECT_EQ(selectGait(0.0, 0.0, GaitType::Walk, s), GaitType::Stand);
  EXPECT_EQ(selectGait(0.4, 0.0, GaitType::Stand, s), GaitType::Walk);
  EXPECT_EQ(selectGait(0.65, 0.0, GaitType::Walk, s), GaitType::FastWalk);
  EXPECT_EQ(selectGait(0.55, 0.0, GaitType::FastWalk, s), GaitType::FastWalk);  // hysteresis
  EXPECT_EQ(selectGait(0.45, 0.0, GaitType::FastWalk, s), GaitType::Walk);
  EXPECT_EQ(selectGait(1.6, 0.0, GaitType::FastWalk, s), GaitType::Run);
  EXPECT_EQ(selectGait(1.05, 0.0, GaitType::Run, s), GaitType::Run);
  EXPECT_EQ(selectGait(std::nan(""), 0.0, GaitType::Run, s), GaitType::Stand);
  // walk -> run -> fast walk -> stand: each switch happens exactly at a left touchdown, both
  // feet are never in the air in a walk, and the swing phase never jumps
  const GaitType seq[] = {GaitType::Run, GaitType::FastWalk, GaitType::Stand};
  for (int i = 0; i < 200; ++i) gs.update(kDt, GaitType::Walk);
  Scalar prev_s[2] = {gs.swingPhase(0), gs.swingPhase(1)};
  for (GaitType g : seq) {
    const GaitType before = gs.gait();
    bool switched = false;
    for (int i = 0; i < 2000 && !switched; ++i) {
      const bool left_was = gs.inContact(0);
      gs.update(kDt, g);
      if (gs.gait() != before) {
        switched = true;
        EXPECT_TRUE(!left_was && gs.inContact(0)) << "switch not at a left touchdown";
        EXPECT_NEAR(gs.cycleTime(), 0.0, 1e-12);
      }
      for (int sd = 0; sd < 2; ++sd) {
        const Scalar sp = gs.swingPhase(sd);
        if (!gs.inContact(sd) && prev_s[sd] > 0.0) {
          EXPECT_LT(std::abs(sp - prev_s[sd]), 0.02) << to_string(g);
        }
        prev_s[sd] = sp;
      }
    }
    EXPECT_TRUE(switched) << to_string(g);
    EXPECT_EQ(gs.gait(), g);
  }
  // after Stand is reached, any foot still swinging lands and then both stay down
  for (int i = 0; i < 1000; ++i) gs.update(kDt, GaitType::Stand);
  EXPECT_EQ(gs.phase(), ContactPhase::DS);
}

TEST(Gait, EarlyAndLateTouchdown) {
  GaitSchedule gs;
  gs.reset(GaitType::Walk);
  bool meas[2] = {true, true};
  // right foot swings from 0.1 s to 0.4 s; report contact at 0.33 s (phase 0.77 > 0.6): early
  meas[1] = false;
  int i = 0;
  for (; i < 330; ++i) gs.update(kDt, GaitType::Walk, meas);
  ASSERT_FALSE(gs.inContact(1));
  meas[1] = true;
  gs.update(kDt, GaitType::Walk, meas);
  EXPECT_TRUE(gs.inContact(1));
  EXPECT_EQ(gs.foot(1).last_touchdown, TouchdownKind::Early);
  EXPECT_EQ(gs.phase(), ContactPhase::DS);
  // a contact flag early in the swing (phase < 0.6) is ignored (e.g. scuffing at lift-off)
  GaitSchedule g2;
  g2.reset(GaitType::Walk);
  bool m2[2] = {true, false};
  for (int k = 0; k < 150; ++k) g2.update(kDt, GaitType::Walk, m2);
  m2[1] = true;
  g2.update(kDt, GaitType::Walk, m2);
  EXPECT_FALSE(g2.inContact(1));
  // late: no contact at 0.4 s -> extended swing (phase 1), touchdown when contact arrives
  GaitSchedule g3;
  g3.reset(GaitType::Walk);
  bool m3[2] = {true, false};
  for (int k = 0; k < 430; ++k) g3.update(kDt, GaitType::Walk, m3);
  EXPECT_FALSE(g3.inContact(1));
  EXPECT_EQ(g3.swingPhase(1), 1.0);
  EXPECT_EQ(g3.timeLeft(1), 0.0);
  m3[1] = true;
  g3.update(kDt, GaitType::Walk, m3);
  EXPECT_TRUE(g3.inContact(1));
  EXPECT_EQ(g3.foot(1).last_touchdown, TouchdownKind::Late);
  // never any contact: forced after the bound (0.08 s), then the gait goes on
  GaitSchedule g4;
  g4.reset(GaitType::Walk);
  bool m4[2] = {true, false};
  int forced_at = -1;
  bool lifted = false;
  for (int k = 0; k < 600 && forced_at < 0; ++k) {
    g4.update(kDt, GaitType::Walk, m4);
    lifted = lifted || !g4.inContact(1);
    if (lifted && g4.inContact(1)) forced_at = k + 1;
  }
  EXPECT_NEAR(forced_at, 480, 1);
  EXPECT_EQ(g4.foot(1).last_touchdown, TouchdownKind::Forced);
  // bad dt never breaks a tick
  EXPECT_EQ(g4.update(std::nan(""), GaitType::Walk, m4), g4.phase());
}

TEST(Swing, BoundaryConditions) {
  SwingTrajectory sw;
  sw.p0 = Vector3(0.1, 0.1, 0.0);
  sw.p1 = Vector3(0.5, 0.15, 0.02);
  sw.yaw0 = 3.0;
  sw.yaw1 = -3.0;  // wraps: the foot turns +0.28 rad, not -6
  sw.duration = 0.35;
  Vector3 p, v, a;
  sw.evaluate(0.0, p, v, a);
  EXPECT_LT((p - sw.p0).norm(), 1e-15);
  EXPECT_LT(v.norm() + a.norm(), 1e-12);
  sw.evaluate(sw.duration, p, v, a);
  EXPECT_LT((p - sw.p1).norm(), 1e-15);
  EXPECT_LT(v.norm() + a.norm(), 1e-12);
  sw.evaluate(0.5 * sw.duration, p, v, a);  // apex: h above the straight line
  EXPECT_NEAR(p.z() - 0.5 * (sw.p0.z() + sw.p1.z()), sw.settings.lift_height, 1e-15);
  Scalar y, r, ac;
  sw.evaluateYaw(sw.duration, y, r, ac);
  EXPECT_NEAR(y, 3.0 + (2 * std::numbers::pi - 6.0), 1e-12);
  EXPECT_LT(std::abs(r) + std::abs(ac), 1e-12);
}

TEST(Swing, ContinuityByFiniteDifferences) {
  SwingTrajectory sw;
  sw.p0 = Vector3(-0.2, 0.1, 0.0);
  sw.p1 = Vector3(0.3, 0.12, 0.0);
  sw.yaw0 = 0.1;
  sw.yaw1 = 0.4;
  sw.duration = 0.3;
  test::WorstError ev("swing v vs central FD of p"), ea("swing a vs central FD of v"), ej("swing jump |dp|/h");
  const Scalar h = 1e-6;
  for (Scalar t = 0.0; t <= sw.duration + 0.05; t += 1e-3) {  // includes the S3 extension
    Vector3 pm, vm, am, p, v, a, pp, vp, ap;
    sw.evaluate(t - h, pm, vm, am);
    sw.evaluate(t, p, v, a);
    sw.evaluate(t + h, pp, vp, ap);
    if (t >= h) {
      ev.add(((pp - pm) / (2 * h) - v).norm());
      ea.add(((vp - vm) / (2 * h) - a).norm());
    }
    const auto ref = sw.reference(t);
    ej.add((ref.p - p).norm() + (ref.twist.tail<3>() - v).norm());
  }
  // central FD with h = 1e-6: truncation ~h^2 |p'''| ~1e-9 and roundoff ~1e-16/h for v
  // (measured 5e-10); for a the jerk jumps at s = 0, 1 and at the S3 ramp ends give O(h |Δjerk|)
  // (measured 4e-4), while a jump of the acceleration itself would show as ~|Δa|/2 (5 m/s² for a
  // linear S3 ramp). Bounds 10x.
  EXPECT_LT(ev.value(), 5e-9);
  EXPECT_LT(ea.value(), 4e-3);
  EXPECT_LT(ej.value(), 1e-15);
  // S3: velocity continuous at the end of the swing, then descending at v_d
  Vector3 p, v, a;
  sw.evaluate(sw.duration + 0.1, p, v, a);
  EXPECT_NEAR(v.z(), -sw.settings.descent_speed, 1e-12);
}

TEST(Footstep, AnalyticCases) {
  FootstepSettings s;
  FootstepInput in;
  in.com = Vector3(1.0, 2.0, 0.9);
  in.height = 0.9;
  // standing: under the nominal offset
  Foothold f = planFoothold(0, in, 0.2, 0.5, s);
  EXPECT_LT((f.p - Vector3(1.0, 2.1, 0.0)).norm(), 1e-12);
  EXPECT_FALSE(f.clamped);
  // v = v_cmd = 0.5 m/s forward: p_td = c + v t_td, + T_st/2 v (Raibert), no feedback term
  in.v_cmd = Vector3(0.5, 0, 0);
  in.com_vel = Vector3(0.5, 0, 0);
  f = planFoothold(1, in, 0.2, 0.5, s);
  EXPECT_LT((f.p - Vector3(1.0 + 0.1 + 0.125, 1.9, 0.0)).norm(), 1e-12);
  // 0.2 m/s slower than commanded: capture-point term sqrt(h/g) (v - v_cmd)
  in.com_vel = Vector3(0.3, 0, 0);
  f = planFoothold(1, in, 0.2, 0.5, s);
  EXPECT_NEAR(f.p.x(), 1.0 + 0.1 + 0.125 - 0.2 * std::sqrt(0.9 / 9.81), 1e-12);
  // yawed body, turning: yaw at touchdown and the rotated offset; centrifugal term outward
  FootstepInput t;
  t.com = Vector3::Zero();
  t.yaw = std::numbers::pi / 2;
  t.v_cmd = Vector3(0.4, 0, 0);
  t.com_vel = Vector3(0, 0.4, 0);
  t.yaw_rate_cmd = 0.0;
  f = planFoothold(0, t, 0.0, 0.4, s);
  EXPECT_NEAR(f.yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_LT((f.p - Vector3(-0.1, 0.08, 0.0)).norm(), 1e-12);  // left of +y is -x
  t.yaw_rate_cmd = 0.5;
  const Foothold g = planFoothold(0, t, 0.0, 0.4, s);
  // v_w x w e_z = (0, 0.4, 0) x (0, 0, 0.5) = (0.2, 0, 0): scaled by h/(2g); the CoM velocity
  // matches the command, so only the centrifugal term changes the foothold
  EXPECT_NEAR(g.p.x() - f.p.x(), 0.5 * (0.9 / 9.81) * 0.2, 1e-12);
  // kinematic box: a huge velocity error clamps to the box edge
  in.com_vel = Vector3(5.0, 0, 0);
  f = planFoothold(0, in, 0.0, 0.5, s);
  EXPECT_TRUE(f.clamped);
  EXPECT_NEAR(f.p.x() - in.com.x(), s.box_max[0].x(), 1e-12);
  // bad input never gives NaN
  in.com_vel.x() = std::nan("");
  f = planFoothold(0, in, 0.1, 0.5, s);
  EXPECT_TRUE(f.p.allFinite());
}
}  // namespace test_gait_swing_footstep
