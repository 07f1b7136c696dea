// The planner (planner.hpp) closing the loop on the nonlinear single rigid body (srb_sim.hpp):
// the CoM follows the commanded speed through walk, fast walk and run; no heap in the tick.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "spwbc/locomotion/planner.hpp"
#include "srb_sim.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_planner {

using namespace spwbc;
using namespace spwbc::locomotion;

namespace {
constexpr int kN = 10;
constexpr Scalar kDt = 1e-3;

using Loop = test::SrbClosedLoop<kN>;
Loop& loop() {
  static Loop l;
  return l;
}
}  // namespace

TEST(Planner, FollowsSpeedThroughWalkFastWalkRunAndStops) {
  Loop& l = loop();
  l.start();
  LocomotionCommand cmd;
  cmd.height = 0.85;
  struct Segment { Scalar v, t; GaitType expect; };
  // rest -> 0.4 (walk) -> 0.9 (fast walk) -> 1.6 (run) -> 0 (stand); the ramp is 0.8 m/s^2
  const Segment segs[] = {{0.4, 4.0, GaitType::Walk}, {0.9, 4.0, GaitType::FastWalk}, {1.6, 5.0, GaitType::Run},
                          {0.0, 5.0, GaitType::Stand}};
  Scalar worst_tilt = 0, worst_dz = 0;
  for (const auto& sg : segs) {
    cmd.velocity = Vector3(sg.v, 0, 0);
    const int n = int(sg.t / kDt);
    Scalar vsum = 0;
    int vn = 0;
    for (int i = 0; i < n; ++i) {
      l.tick(cmd);
      const Vector3 th = eulerZYXFromRotation(l.x.R);
      worst_tilt = std::max(worst_tilt, std::max(std::abs(th.x()), std::abs(th.y())));
      worst_dz = std::max(worst_dz, std::abs(l.x.c.z() - 0.85));
      if (i >= n / 2) {
        vsum += l.x.v.x();
        ++vn;
      }
    }
    const Scalar vmean = vsum / vn;
    std::printf("[ measured ] command %.1f m/s (%s): mean v_x over the last half %.3f m/s, v_y at end %.3f\n", sg.v,
                to_string(l.planner.schedule.gait()), vmean, l.x.v.y());
    EXPECT_EQ(l.planner.schedule.gait(), sg.expect);
    EXPECT_NEAR(vmean, sg.v, 0.05 + 0.05 * sg.v);  // measured within ~1 %: bound 5 % + 5 cm/s
  }
  std::printf("[ measured ] worst roll/pitch %.3f rad, worst |z - 0.85| %.3f m, fallbacks %d\n", worst_tilt, worst_dz,
              l.fallbacks);
  EXPECT_EQ(l.fallbacks, 0);
  EXPECT_LT(worst_tilt, 0.1);
  EXPECT_LT(worst_dz, 0.05);
  EXPECT_EQ(l.planner.schedule.phase(), ContactPhase::DS);
}

// Stopping while the measured CoM sways sideways at the gait frequency, as stepping in place makes
// it (±0.1-0.18 m/s in the biped's MuJoCo runs): the Stand decision reads the low-passed CoM
// velocity, so the sway alone does not keep the robot stepping. The sway is a ±0.15 m/s square wave
// at 1.25 Hz added to the measured lateral velocity (the body itself stops); through the 0.4 s
// low-pass it is ±0.07 m/s, below stand_max_speed = 0.1. With the raw velocity (filter 0) the
// planner never stands, so the test can fail.
TEST(Planner, StopsDespiteLateralSwayOfTheMeasuredCom) {
  for (const Scalar filter : {0.4, 0.0}) {
    Loop& l = loop();
    l.start();
    l.planner.settings.stand_speed_filter = filter;
    LocomotionCommand cmd;
    cmd.height = 0.85;
    cmd.velocity = Vector3(0.4, 0, 0);
    for (int i = 0; i < 3000; ++i) l.tick(cmd);  // walking at 0.4 m/s
    ASSERT_EQ(l.planner.schedule.gait(), GaitType::Walk);
    cmd.velocity.setZero();
    Scalar t_stand = -1;
    for (int i = 0; i < 6000; ++i) {
      l.tick(cmd);
      l.m.pdot.y() += std::sin(2.0 * 3.141592653589793 * 1.25 * i * kDt) >= 0 ? 0.15 : -0.15;
      if (t_stand < 0 && l.planner.schedule.gait() == GaitType::Stand) t_stand = i * kDt;
    }
    std::printf("[ measured ] stand_speed_filter %.1f s: Stand after %.3f s (-1: never)\n", filter, t_stand);
    l.planner.settings.stand_speed_filter = PlannerSettings{}.stand_speed_filter;
    if (filter > 0) {
      EXPECT_EQ(l.planner.schedule.gait(), GaitType::Stand);
      EXPECT_GT(t_stand, 0.0);
      EXPECT_LT(t_stand, 4.0);
    } else {
      EXPECT_NE(l.planner.schedule.gait(), GaitType::Stand);
    }
  }
}

TEST(NoMalloc, PlannerTickWithMpcScheduleAndSwing) {
  Loop& l = loop();
  l.start();
  LocomotionCommand cmd;
  cmd.velocity = Vector3(0.5, 0, 0);
  cmd.yaw_rate = 0.2;
  for (int i = 0; i < 500; ++i) l.tick(cmd);  // warm up into walking
  long allocations = -1;
  int solves = 0;
  {
    test::NoMallocScope guard;
    for (int i = 0; i < 1500; ++i) {
      cmd.velocity.x() = i < 700 ? 0.5 : 1.6;
      l.tick(cmd);
      solves += l.planner.status().solved_this_tick;
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(solves, 100);
  EXPECT_TRUE(l.refs.body.p.allFinite());
}

// The MPC off the control tick (PlannerSettings::external_mpc). Planner B sees the measurements of
// the inline planner A's closed loop; B's problems are taken after each tick and solved by a second
// CentroidalMpc configured as A's, and handed back `latency` ticks after their measurement. Checked
// against things B does not compute itself: at every tick B's references are the last solution
// handed back evaluated at its age, tau = (tick - stamp) dt; with latency 1, on every tick where A
// did not solve, B's references are A's (the same problem solved by the same code, one tick
// later); and B's tick does not allocate.
TEST(Planner, ExternalMpcUsesEachSolutionAtItsAge) {
  for (const int latency : {1, 7}) {
    Loop& a = loop();
    a.start();
    static LocomotionPlanner<kN> b;
    static CentroidalMpc<kN> worker;
    static MpcInput<kN> request;
    static MpcTrajectory<kN> pending, used;
    b.mpc.model = worker.model = a.planner.mpc.model;
    b.mpc.settings = worker.settings = a.planner.mpc.settings;
    b.settings.external_mpc = true;
    b.reset(a.m);
    used = b.mpc.trajectory();  // reset() solved once: the references of the first ticks
    ASSERT_EQ(used.status, MpcStatus::Optimal);
    long used_stamp = -1, stamp = 0, due = -1;
    test::PlannerRefs rb;
    LocomotionCommand cmd;
    cmd.height = 0.85;
    test::WorstError w_age("external MPC: references vs the solution at its age"),
        w_inline("external MPC (latency 1) vs inline, ticks without a solve");
    int solves = 0, compared = 0;
    long allocations = 0;
    for (long t = 0; t < 6000; ++t) {
      cmd.velocity = Vector3(t < 3000 ? 0.5 : 1.2, 0, 0);
      if (due >= 0 && t >= due) {
        b.publishMpcSolution(pending, stamp);
        used = pending;
        used_stamp = stamp;
        due = -1;
      }
      const LocomotionMeasurement m = a.m;
      a.tick(cmd);
      {
        test::NoMallocScope guard;
        b.update(kDt, cmd, m, rb);
        if (due < 0 && b.takeMpcRequest(request, stamp)) {
          ASSERT_LE(stamp, t);  // a problem posted while the solver was busy waits for it
          if (latency == 1) ASSERT_EQ(stamp, t);
          worker.solve(request);
          pending = worker.trajectory();
          due = stamp + latency;
          ++solves;
        }
        allocations += guard.allocations();
      }
      const Scalar tau = Scalar(t - used_stamp) * kDt;
      const wbc::FrameReference e = used.bodyReference(tau);
      Scalar err = (rb.body.p - e.p).norm() + (rb.body.R - e.R).norm() + (rb.body.twist - e.twist).norm() +
                   (rb.body.accel - e.accel).norm();
      for (int sd = 0; sd < 2; ++sd)
        if (b.schedule.inContact(sd)) err += (rb.wrench[sd] - used.wrenchAt(tau, sd)).norm() / 600.0;
      w_age.add(err);
      if (latency == 1 && !a.last.solved_this_tick && used_stamp >= 0) {
        ++compared;
        w_inline.add((rb.body.p - a.refs.body.p).norm() + (rb.body.twist - a.refs.body.twist).norm() +
                     (rb.body.accel - a.refs.body.accel).norm() +
                     ((rb.wrench[0] - a.refs.wrench[0]).norm() + (rb.wrench[1] - a.refs.wrench[1]).norm()) / 600.0);
      }
    }
    std::printf("[ measured ] latency %d ticks: %d solves handed back, %d ticks compared with the inline planner\n",
                latency, solves, compared);
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(solves, 500);
    // measured 4.8e-16: tau accumulates dt tick by tick in the planner and is (t - stamp) dt here
    EXPECT_LT(w_age.value(), 1e-12);
    if (latency == 1) {
      EXPECT_GT(compared, 4000);
      EXPECT_LT(w_inline.value(), 1e-12);  // same problems, same solver: measured 0 (bit for bit)
    }
  }
}
}  // namespace test_planner
