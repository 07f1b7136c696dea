// The planner (planner.hpp) closing the loop on the nonlinear single rigid body (srb_sim.hpp):
// the CoM follows the commanded speed through walk, fast walk and run; no heap in the tick.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "spwbc/locomotion/planner.hpp"
#include "srb_sim.hpp"
#include "test_utils.hpp"

#include <limits>
#include <numbers>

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
// The shared loop started at heading `yaw` against an unmodelled force of `force` newtons backwards
// along the heading, with P3's gains (index GaitType); `cmd` runs along the heading at `speed`.
Loop& startAgainstForce(Scalar force, const std::array<Scalar, 4>& gains, Scalar speed, LocomotionCommand& cmd,
                        Scalar yaw = 0.0) {
  Loop& l = loop();
  l.start(yaw);
  l.external_force = -force * Vector3(std::cos(yaw), std::sin(yaw), 0);
  l.planner.settings.velocity_integral_gain = gains;
  cmd = LocomotionCommand{};
  cmd.height = 0.85;
  cmd.velocity = Vector3(speed, 0, 0);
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

// P3 against a steady-state deficit: a 40 N backward force on the CoM that the planner does not
// model (as the WBC does not realise the rigid body's forward force exactly) keeps the run below
// its 1.6 m/s command; the run's integral correction brings it to the command. The robot runs
// along a heading of 1 rad, so that a correction in world axes instead of body-yaw axes would
// miss. The correction is zero while the ramp has not reached its target, bounded by its limit
// (a third pass with the bound at 0.1 m/s holds it there, short of the command), untouched in the
// gaits whose gain is zero, and decays to nothing after the stop.
TEST(Planner, VelocityIntegralRemovesASteadyStateDeficit) {
  constexpr Scalar kYaw = 1.0;
  const Vector3 heading(std::cos(kYaw), std::sin(kYaw), 0);
  Scalar vmean[3] = {0, 0, 0}, last_norm[3] = {0, 0, 0};
  for (int pass = 0; pass < 3; ++pass) {
    LocomotionCommand cmd;
    Loop& l = startAgainstForce(40, {0.0, 0.0, 0.0, pass > 0 ? 0.5 : 0.0}, 1.6, cmd, kYaw);
    auto& st = l.planner.settings;
    st.velocity_integral_limit = pass == 2 ? 0.1 : 0.3;
    Scalar vsum = 0, worst_norm = 0;
    int vn = 0;
    bool integrated_while_ramping = false, other_gaits_touched = false;
    const int n = 12000;
    for (int i = 0; i < n; ++i) {
      const bool ramping = (l.planner.filteredVelocity() - Vector3(1.6, 0, 0)).norm() > 1e-3 &&
                           l.planner.velocityCorrection(GaitType::Run).norm() == 0.0;
      l.tick(cmd);
      if (ramping && l.planner.velocityCorrection(GaitType::Run).norm() != 0.0 &&
          (l.planner.filteredVelocity().head<2>() - Vec<2>(1.6, 0)).norm() > 2e-3)
        integrated_while_ramping = true;
      worst_norm = std::max(worst_norm, l.planner.velocityCorrection(GaitType::Run).norm());
      for (const GaitType g : {GaitType::Stand, GaitType::Walk, GaitType::FastWalk})
        other_gaits_touched = other_gaits_touched || l.planner.velocityCorrection(g).norm() != 0.0;
      if (i >= n - 4000) {
        vsum += l.x.v.dot(heading);
        ++vn;
      }
    }
    vmean[pass] = vsum / vn;
    last_norm[pass] = l.planner.velocityCorrection(GaitType::Run).norm();
    EXPECT_EQ(l.planner.schedule.gait(), GaitType::Run);
    EXPECT_FALSE(integrated_while_ramping);
    EXPECT_FALSE(other_gaits_touched);
    EXPECT_LE(worst_norm, st.velocity_integral_limit + 1e-12);
    std::printf("[ measured ] gain %.1f, bound %.1f: mean speed along the heading over the last 4 s %.4f m/s (command 1.6), "
                "correction (%.4f, %.4f) m/s, fallbacks %d\n", st.velocity_integral_gain[3], st.velocity_integral_limit,
                vmean[pass], l.planner.velocityCorrection(GaitType::Run).x(), l.planner.velocityCorrection(GaitType::Run).y(),
                l.fallbacks);
    EXPECT_EQ(l.fallbacks, 0);
    if (pass == 1) {
      l.external_force.setZero();
      cmd.velocity.setZero();  // the stop: the correction decays while the command ramps down
      for (int i = 0; i < 8000; ++i) l.tick(cmd);
      EXPECT_EQ(l.planner.schedule.gait(), GaitType::Stand);
      EXPECT_LT(l.planner.velocityCorrection(GaitType::Run).norm(), 1e-4);
    }
  }
  EXPECT_LT(vmean[0], 1.6 - 0.05);  // without P3 the force costs the run speed
  EXPECT_NEAR(vmean[1], 1.6, 0.01);  // with it the command is met
  EXPECT_NEAR(last_norm[2], 0.1, 1e-12);  // held at the bound,
  EXPECT_LT(vmean[2], vmean[1] - 0.05);   // short of the command
  EXPECT_GT(vmean[2], vmean[0] + 0.05);
}

// The gait is selected from the ramp without the current gait's correction: at 1.05 m/s, below the
// run's 1.1 m/s threshold, a fast walk slowed by a 40 N backward force gets a correction that takes
// the ramp past 1.1 m/s, and stays a fast walk.
TEST(Planner, VelocityIntegralDoesNotSelectTheGait) {
  LocomotionCommand cmd;
  Loop& l = startAgainstForce(40, {0.0, 0.0, 0.5, 0.0}, 1.05, cmd);
  bool ran = false;
  Scalar vf_max = 0, vsum = 0;
  int vn = 0;
  const int n = 12000;
  for (int i = 0; i < n; ++i) {
    l.tick(cmd);
    ran = ran || l.planner.schedule.gait() == GaitType::Run;
    vf_max = std::max(vf_max, l.planner.filteredVelocity().x());
    if (i >= n - 4000) {
      vsum += l.x.v.x();
      ++vn;
    }
  }
  std::printf("[ measured ] fast walk at 1.05 m/s: ramp up to %.3f m/s, mean v_x over the last 4 s %.4f m/s, correction %.4f m/s\n",
              vf_max, vsum / vn, l.planner.velocityCorrection(GaitType::FastWalk).x());
  EXPECT_GT(vf_max, l.planner.schedule.settings.v_run + 0.02);  // the corrected ramp passed the threshold
  EXPECT_FALSE(ran);
  EXPECT_NEAR(vsum / vn, 1.05, 0.02);

  // A run at 1.05 m/s (inside the run's hysteresis band) with its correction at work, then 0.95
  // m/s: the fast walk is selected and kept. (The ramp still holds the run's decaying correction
  // after the switch, which the fast walk does not subtract: the request can go back to the run
  // for a while, as measured here; the last 3 s are a fast walk throughout.)
  startAgainstForce(60, {0.0, 0.0, 0.0, 0.5}, 1.6, cmd);
  for (int i = 0; i < 6000; ++i) l.tick(cmd);
  cmd.velocity = Vector3(1.05, 0, 0);
  for (int i = 0; i < 6000; ++i) l.tick(cmd);
  ASSERT_EQ(l.planner.schedule.gait(), GaitType::Run);
  const Scalar e_run = l.planner.velocityCorrection(GaitType::Run).norm();
  cmd.velocity = Vector3(0.95, 0, 0);
  int changes = 0;
  bool fast_walk_at_the_end = true;
  GaitType last = l.planner.schedule.requested();
  for (int i = 0; i < 6000; ++i) {
    l.tick(cmd);
    changes += l.planner.schedule.requested() != last;
    last = l.planner.schedule.requested();
    if (i >= 3000) fast_walk_at_the_end = fast_walk_at_the_end && l.planner.schedule.gait() == GaitType::FastWalk;
  }
  std::printf("[ measured ] run (correction %.3f m/s) -> 0.95 m/s: %d changes of the requested gait, then %s\n", e_run,
              changes, to_string(l.planner.schedule.gait()));
  EXPECT_GT(e_run, 0.1);
  EXPECT_TRUE(fast_walk_at_the_end);
}

// Bad P3 settings and measurements give no correction and finite references: a non-finite or
// negative gain is off; a bound that is NaN, 0 or negative gives e = 0; an infinite bound with an
// infinite gain too; ticks with a non-finite measurement do not integrate.
TEST(Planner, VelocityIntegralBadSettingsGiveNoCorrection) {
  const Scalar inf = std::numeric_limits<Scalar>::infinity(), nan = std::numeric_limits<Scalar>::quiet_NaN();
  struct Case { Scalar gain, bound; };
  const Case cases[] = {{inf, 0.3}, {nan, 0.3}, {-1.0, 0.3}, {0.5, nan}, {0.5, 0.0}, {0.5, -1.0}, {inf, inf}};
  for (const Case& k : cases) {
    LocomotionCommand cmd;
    Loop& l = startAgainstForce(40, {0.0, 0.0, 0.0, k.gain}, 1.6, cmd);
    l.planner.settings.velocity_integral_limit = k.bound;
    bool finite = true;
    Scalar worst = 0;
    for (int i = 0; i < 5000; ++i) {
      l.tick(cmd);
      worst = std::max(worst, l.planner.velocityCorrection(GaitType::Run).norm());
      finite = finite && l.planner.filteredVelocity().allFinite() && l.refs.body.p.allFinite() &&
               l.refs.body.twist.allFinite() && l.refs.wrench[0].allFinite() && l.refs.wrench[1].allFinite();
    }
    EXPECT_EQ(l.planner.schedule.gait(), GaitType::Run) << k.gain << " " << k.bound;
    EXPECT_EQ(worst, 0.0) << k.gain << " " << k.bound;
    EXPECT_TRUE(finite) << k.gain << " " << k.bound;
  }
  // a valid run with its correction at work, then 300 ticks of non-finite measurements
  LocomotionCommand cmd;
  Loop& l = startAgainstForce(40, {0.0, 0.0, 0.0, 0.5}, 1.6, cmd);
  for (int i = 0; i < 6000; ++i) l.tick(cmd);
  const Scalar before = l.planner.velocityCorrection(GaitType::Run).norm();
  Scalar worst = 0;
  for (int i = 0; i < 300; ++i) {
    l.m.pdot.x() = nan;
    l.tick(cmd);
    worst = std::max(worst, l.planner.velocityCorrection(GaitType::Run).norm());
  }
  std::printf("[ measured ] correction %.4f m/s before 300 non-finite measurements, at most %.4f during\n", before, worst);
  EXPECT_GT(before, 0.1);
  EXPECT_LE(worst, before);  // decays, never integrates the stale state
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
  l.planner.settings.velocity_integral_gain = {0.0, 0.3, 0.3, 0.3};  // P3 in the tick too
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

// P2, the reference height of a gait with flight phases, checked by finite differences and a
// ballistic flight computed here: ż is dz/dt (central differences of z), z and ż are continuous at
// touchdown and lift-off, a point leaving at the lift-off state under gravity alone reaches the
// touchdown state after T_f, the stance's mean vertical acceleration (from differenced heights)
// carries the weight over the stride, g T / (2 T_st) - g, and the stance swings ±a/2 about h.
// Without flight phases the reference is the constant height of P1.
TEST(Planner, FlightHeightReferenceIsBallisticAndCarriesTheWeight) {
  const GaitTiming run{0.6, 0.22};
  const Scalar g = 9.81, h = 0.9, half = 0.3, tst = 0.22, tf = 0.08;
  const Scalar v0 = 0.5 * g * tf, a = v0 * tst / std::numbers::pi;
  auto at = [&](Scalar t) { return flightHeightReference(run, t, h, g); };
  const Scalar d = 1e-6;
  Scalar worst_rate = 0, worst_acc = 0, zmin = 1e9, zmax = -1e9;
  for (int k = 0; k < 600; ++k) {
    const Scalar t = half * 7 + 1e-4 + (half - 2e-4) * k / 599.0;  // the 8th stance and the flight after it
    const Scalar tau = std::fmod(t, half);
    if (std::abs(tau - tst) < 2 * d) continue;  // not across the lift-off
    worst_rate = std::max(worst_rate, std::abs((at(t + d).z - at(t - d).z) / (2 * d) - at(t).zdot));
    if (tau > tst) worst_acc = std::max(worst_acc, std::abs((at(t + d).zdot - at(t - d).zdot) / (2 * d) + g));
  }
  for (int k = 0; k <= 22000; ++k) {  // the stance, touchdown and lift-off included, every 10 µs
    const Scalar z = at(half * 7 + tst * k / 22000.0).z;
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  }
  // the lift-off state, then a ballistic flight of T_f computed here
  const HeightReference lo = at(half * 7 + tst), td = at(half * 8);
  const Scalar z_land = lo.z + lo.zdot * tf - 0.5 * g * tf * tf, zd_land = lo.zdot - g * tf;
  const HeightReference lo_m = at(half * 7 + tst - 1e-9), td_m = at(half * 8 - 1e-9);
  // the mean stance acceleration from one-sided differences of z at both ends of the stance
  const Scalar t0 = half * 7;
  const Scalar rate0 = (at(t0 + 2 * d).z - at(t0).z) / (2 * d);
  const Scalar rate1 = (at(t0 + tst).z - at(t0 + tst - 2 * d).z) / (2 * d);
  const Scalar mean_acc = (rate1 - rate0) / tst, weight_acc = g * run.period / (2 * tst) - g;
  std::printf("[ measured ] P2: |zdot - dz/dt| %.2e m/s, flight |zddot + g| %.2e m/s^2, landing %.2e m / %.2e m/s, "
              "stance mean acceleration %.7f vs %.7f m/s^2 (%.1e), stance extremes off h -+ a/2 by %.1e / %.1e m, "
              "jumps at lift-off and touchdown %.1e m, %.1e m/s\n",
              worst_rate, worst_acc, std::abs(z_land - td.z), std::abs(zd_land - td.zdot), mean_acc, weight_acc,
              std::abs(mean_acc - weight_acc), std::abs(zmin - (h - 0.5 * a)), std::abs(zmax - (h + 0.5 * a)),
              std::abs(lo.z - lo_m.z) + std::abs(td.z - td_m.z), std::abs(lo.zdot - lo_m.zdot) + std::abs(td.zdot - td_m.zdot));
  // central differences: truncation d^2 |z'''| / 6 ~ 1e-12 and rounding 1e-16 / d ~ 1e-10
  EXPECT_LT(worst_rate, 1e-9);  // measured 1.5e-10
  EXPECT_LT(worst_acc, 1e-8);   // rounding of differenced velocities, 1e-16 |zdot| / d: measured 1.4e-9
  EXPECT_LT(std::abs(z_land - td.z), 1e-15);    // measured 1e-16
  EXPECT_LT(std::abs(zd_land - td.zdot), 1e-14);  // measured 3.7e-15
  // continuous z and zdot: the jumps over 1e-9 s are the slopes times 1e-9 (measured 7.9e-10, 9.8e-9)
  EXPECT_LT(std::abs(lo.z - lo_m.z) + std::abs(td.z - td_m.z), 1e-8);
  EXPECT_LT(std::abs(lo.zdot - lo_m.zdot) + std::abs(td.zdot - td_m.zdot), 1e-7);
  // one-sided differences at the ends of the stance, where z'' = 0: measured 1.1e-9
  EXPECT_NEAR(mean_acc, weight_acc, 1e-8);
  // the samples include mid-stance (the minimum), touchdown and lift-off (the maximum): measured 1.1e-16
  EXPECT_NEAR(zmin, h - 0.5 * a, 1e-15);
  EXPECT_NEAR(zmax, h + 0.5 * a, 1e-15);
  // no flight phases, the start double support before the timeline (t < 0), bad input: P1's height
  for (const GaitTiming& w : {GaitTiming{0.8, 0.5}, GaitTiming{0.6, 0.3}}) {
    const HeightReference c = flightHeightReference(w, 0.123, h, g);
    EXPECT_EQ(c.z, h);
    EXPECT_EQ(c.zdot, 0.0);
  }
  for (const Scalar t : {-0.05, -0.299, std::numeric_limits<Scalar>::quiet_NaN()}) {
    const HeightReference c = flightHeightReference(run, t, h, g);
    EXPECT_EQ(c.z, h);
    EXPECT_EQ(c.zdot, 0.0);
  }
}

// P2 in the planner's MPC problem (buildMpcInput): on every solve in the run the reference height and
// vertical velocity of each step are P2 at the step's time on the schedule's clock (x_ref[k] is the
// reference of x_{k+1}: cycle time + (k + 1) dt); in the walk, and in the run with
// PlannerSettings::flight_height_reference off, P1's constant height and zero vertical velocity.
TEST(Planner, MpcReferenceHeightFollowsTheFlightsOnlyInTheRun) {
  Loop& l = loop();
  l.start();
  LocomotionCommand cmd;
  cmd.height = 0.85;
  cmd.velocity = Vector3(1.6, 0, 0);
  const Scalar dt = l.planner.mpc.settings.dt, g = -l.planner.mpc.model.gravity.z();
  int run_solves = 0, const_solves = 0, off_solves = 0;
  Scalar worst = 0, worst_const = 0, zdot_max = 0;
  for (int i = 0; i < 7000; ++i) {
    const bool off = i >= 6000;  // the last second in the run with the setting off
    l.planner.settings.flight_height_reference = !off;
    l.tick(cmd);
    if (!l.last.solved_this_tick) continue;
    const auto& in = l.planner.mpcInput();
    const bool run = l.planner.schedule.gait() == GaitType::Run;
    for (int k = 0; k < kN; ++k) {
      const MpcState& xr = in.x_ref[std::size_t(k)];
      if (run && !off) {
        const HeightReference e =
            flightHeightReference(l.planner.schedule.timing(), l.planner.schedule.cycleTime() + dt * (k + 1), 0.85, g);
        worst = std::max(worst, std::abs(xr(5) - e.z) + std::abs(xr(11) - e.zdot));
        zdot_max = std::max(zdot_max, std::abs(xr(11)));
      } else {
        worst_const = std::max(worst_const, std::abs(xr(5) - 0.85) + std::abs(xr(11)));
      }
    }
    (run && !off ? run_solves : (run ? off_solves : const_solves)) += 1;
  }
  std::printf("[ measured ] %d run solves: |x_ref - P2| %.1e; %d walk / %d run-without-P2 solves: |x_ref - P1| %.1e; "
              "max |zdot_ref| %.3f m/s\n",
              run_solves, worst, const_solves, off_solves, worst_const, zdot_max);
  EXPECT_GT(run_solves, 200);
  EXPECT_GT(const_solves, 50);
  EXPECT_GT(off_solves, 50);
  EXPECT_EQ(worst, 0.0);        // the same function at the same times: bit for bit
  EXPECT_EQ(worst_const, 0.0);  // P1 writes h and 0 exactly
  EXPECT_NEAR(zdot_max, 0.5 * g * 0.08, 1e-6);  // the run's lift-off speed v0 = g T_f / 2 is reached
}
}  // namespace test_planner
