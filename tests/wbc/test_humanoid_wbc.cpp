// The second reference robot (parallelogram knees, 2RSS-1U ankles, 4-DoF arms) under the same
// controller template: Table V sizes derived from the description, FD / RD / DMC against the
// independent checks of wbc_checks.hpp (RNEA, loop layer, contact Jacobians), quasi-static
// standing, the Fig. 7 disturbances on the QP's unclamped torques, the parallelogram's unit
// transmission in DMC's mechanism map, and no heap over ticks.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "humanoid_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_humanoid_wbc {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;
using wbc::ContactPhase;

// ξ sizes: FD [v̇ 46, λ_l 22, λ_c 16 per sole]; RD [v̇_bs 6 + 20 serial, λ_l 22, λ_c]; DMC on the
// derived serial model (nv 26: the knees and ankle pitch / roll become actuated joints).
static_assert(HumanoidFdWbc::Problem<0>::NX == 46 + 22 + 32 && HumanoidFdWbc::Problem<1>::NX == 46 + 22 + 16 &&
              HumanoidFdWbc::Problem<3>::NX == 46 + 22);
static_assert(HumanoidRdWbc::Problem<0>::NX == 26 + 22 + 32 && HumanoidRdWbc::Problem<3>::NX == 26 + 22);
static_assert(HumanoidFdWbc::Problem<0>::N_LOOP_ROWS == 22 && HumanoidRdWbc::Problem<0>::N_LOOP_ROWS == 0);
static_assert(HumanoidDmc::PTree::NV == 26 && HumanoidDmc::PTree::NV_ACTUATED == 20 && HumanoidDmc::Problem<0>::NX == 26 + 32);
static_assert([] {
  for (int k : HumanoidRdWbc::Problem<0>::Traits::vsel)
    for (int p : HumanoidTree::parallel_v)
      if (k == p) return false;
  return true;
}(), "RD's variables exclude every parallel DoF (knee motors and couplers, cranks, rods)");

namespace {
template <class Ctrl>
void runRandomStates(HumanoidFixture& f, Ctrl& ctrl, const char* name, WbcChecks& worst, Scalar& min_loop, int& degraded,
                     int& n) {
  for (int k = 0; k < 30 && n < 15; ++k) {
    Vec<51> q;
    Vec<46> v;
    if (!f.randomClosedState(q, v)) continue;
    ++n;
    HumanoidWbcOutput out;
    for (int mode = 0; mode < 4; ++mode) {
      auto ref = f.standing(q);
      ref.mode = mode;
      const auto st = ctrl.tick(q, v, ref, out);
      ASSERT_TRUE(st == wbc::WbcStatus::Ok || st == wbc::WbcStatus::Degraded) << name << " " << qp::to_string(out.qp_status);
      degraded += st == wbc::WbcStatus::Degraded;
      const WbcChecks c = checkSolution<HumanoidDescription>(f.model, f.data, f.loops, f.ld, f.params, q, v, out, mode);
      worst.base = std::max(worst.base, c.base);
      worst.passive = std::max(worst.passive, c.passive);
      worst.actuated = std::max(worst.actuated, c.actuated);
      worst.loop_acc = std::max(worst.loop_acc, c.loop_acc);
      worst.contact = std::max(worst.contact, c.contact);
      min_loop = std::min(min_loop, c.loop_acc);
      EXPECT_LE(c.torque_excess, 1e-6) << name;
    }
  }
  std::printf("[ humanoid ] %s: %d states x 4 modes, %d degraded; worst base %.2e, passive %.2e, actuated %.2e, "
              "loop accel %.2e (min %.2e), contacts %.2e\n", name, n, degraded, worst.base, worst.passive,
              worst.actuated, worst.loop_acc, min_loop, worst.contact);
}
}  // namespace

TEST(HumanoidWbc, FdAndRdAgainstTheFullModel) {
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  static HumanoidFdWbc fd(f.model, f.loops, f.params);
  static HumanoidRdWbc rd(f.model, f.loops, f.params);
  WbcChecks wf, wr;
  Scalar min_f = 1e9, min_r = 1e9;
  int df = 0, dr = 0, nf = 0, nr = 0;
  runRandomStates(f, fd, "FD", wf, min_f, df, nf);
  runRandomStates(f, rd, "RD", wr, min_r, dr, nr);
  EXPECT_GE(nf, 10);
  EXPECT_EQ(df, 0);  // every level feasible by construction: no Degraded tick (measured 0 of 60 each)
  EXPECT_EQ(dr, 0);
  // level-0 rows: same tolerances as the biped's (HQP regularisation bias on ~1e3 N steps)
  EXPECT_LT(wf.base, 1e-5);
  EXPECT_LT(wf.actuated, 1e-6);
  EXPECT_LT(wf.loop_acc, 1e-4);  // FD enforces eq. 6 (the knee loops' 5 rows have rank 2)
  EXPECT_LT(wf.contact, 1e-4);
  EXPECT_LT(wr.base, 1e-5);
  EXPECT_LT(wr.actuated, 1e-6);
  EXPECT_LT(wr.contact, 1e-4);
  EXPECT_GT(min_r, 1e-3);  // RD drops eq. 6
}

TEST(HumanoidWbc, QuasiStaticStandingAllThreeFormulations) {
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  static HumanoidFdWbc fd(f.model, f.loops, f.params);
  static HumanoidRdWbc rd(f.model, f.loops, f.params);
  static HumanoidDmc dmc(f.model, f.loops, f.params);
  ASSERT_TRUE(dmc.ok());
  const Vec<46> v = Vec<46>::Zero();
  const auto ref = f.standing(f.q0);
  const Scalar mg = f.model.totalMass() * 9.81;
  const int knee_motor[2] = {3, 9};  // actuated order per leg: hip yaw, roll, pitch, knee motor, motor a, b
  for (int c = 0; c < 3; ++c) {
    HumanoidWbcOutput out;
    const auto st = c == 0 ? rd.tick(f.q0, v, ref, out) : (c == 1 ? fd.tick(f.q0, v, ref, out) : dmc.tick(f.q0, v, ref, out));
    ASSERT_EQ(st, wbc::WbcStatus::Ok);
    std::printf("[ humanoid ] stance %s: fz %.3f / %.3f N (mg/2 %.3f), knee motors %.4f / %.4f N m, |v̇| %.3g, "
                "max |v̇| at %d\n", c == 0 ? "RD" : (c == 1 ? "FD" : "DMC"), out.wrench[0][5], out.wrench[1][5], 0.5 * mg,
                out.tau_unclamped[knee_motor[0]], out.tau_unclamped[knee_motor[1]], out.vdot.norm(),
                [&] { int k = 0; out.vdot.cwiseAbs().maxCoeff(&k); return k; }());
    // DMC (no loops in its QP) holds the stance to 4e-4 rad/s² and the weight to 1e-3 N. FD and RD
    // leave 0.012-0.018 rad/s² at the passive knees and 0.036 N of the weight unbalanced (measured):
    // the ε-regularised HQP on the knees' rank-deficient loop rows (5 rows of rank 2 each). The
    // tolerances sit about 5x above those values.
    const Scalar tol_f = c == 2 ? 1e-2 : 0.2, tol_a = c == 2 ? 1e-2 : 0.1;
    EXPECT_NEAR(out.wrench[0][5] + out.wrench[1][5], mg, tol_f);
    EXPECT_NEAR(out.wrench[0][5], out.wrench[1][5], 1e-2);
    EXPECT_NEAR(out.tau_unclamped[knee_motor[0]], out.tau_unclamped[knee_motor[1]], 2e-2);  // mirror
    EXPECT_NEAR(out.vdot.norm(), 0.0, tol_a);
  }
}

TEST(HumanoidWbc, ParallelogramKneeHasAUnitTransmissionInTheMechanismMap) {
  // The parallelogram's closed form: knee angle = motor angle, so θ̇_motor = q̇_knee (M = 1) and
  // τ_motor = τ_knee (loops/parallelogram_knee.hpp), independent of the loop Jacobian used here.
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  using Map = wbc::MechanismMap<HumanoidLoops>;
  static_assert(Map::NS == 6 && Map::NAP == 6);
  Map map;
  WorstError err("knee transmission |M_knee - 1|");
  for (int k = 0; k < 10; ++k) {
    Vec<51> q;
    Vec<46> v;
    if (!f.randomClosedState(q, v, 0.3)) continue;
    computeJointJacobians(f.model, f.data, q);
    computeLoopJacobian(f.model, f.data, f.loops, f.ld);
    ASSERT_TRUE(map.compute(f.loops, f.ld));
    for (int s = 0; s < 2; ++s) {
      const int kv = HumanoidTree::idx_v[std::size_t(HumanoidBodies::knee[s])];
      const int mv = HumanoidTree::idx_v[std::size_t(HumanoidBodies::knee_motor[s])];
      int is = -1, ia = -1;
      for (int i = 0; i < Map::NS; ++i) if (Map::serial_v[std::size_t(i)] == kv) is = i;
      for (int i = 0; i < Map::NAP; ++i) if (Map::motor_v[std::size_t(i)] == mv) ia = i;
      ASSERT_GE(is, 0);
      ASSERT_GE(ia, 0);
      err.add(std::abs(map.M(ia, is) - 1.0));
      EXPECT_NEAR(map.M.col(is).norm(), 1.0, 1e-9);  // the knee moves no other motor
    }
  }
  EXPECT_LT(err.value(), 1e-9);  // measured ~1e-15
}

TEST(HumanoidWbc, DisturbancesKeepTheQpTorquesWithinLimits) {
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  static HumanoidFdWbc fd(f.model, f.loops, f.params);
  static HumanoidRdWbc rd(f.model, f.loops, f.params);
  static HumanoidDmc dmc(f.model, f.loops, f.params);
  Vec<20> lim;
  for (int i = 0; i < 20; ++i) lim[i] = f.model.effortLimit[HumanoidTree::actuated_v[std::size_t(i)]];
  Scalar dmc_excess = -1e9;
  for (Scalar speed : {1.5, 2.5, 3.5}) {
    Vec<46> v = Vec<46>::Zero();
    v[3] = speed;
    v[1] = speed / 1.5;
    auto ref = f.standing(f.q0);
    HumanoidWbcOutput o_rd, o_fd, o_dmc;
    ASSERT_EQ(rd.tick(f.q0, v, ref, o_rd), wbc::WbcStatus::Ok);
    ASSERT_EQ(fd.tick(f.q0, v, ref, o_fd), wbc::WbcStatus::Ok);
    ASSERT_EQ(dmc.tick(f.q0, v, ref, o_dmc), wbc::WbcStatus::Ok);
    EXPECT_LE((o_rd.tau_unclamped.cwiseAbs() - lim).maxCoeff(), 1e-6);
    EXPECT_LE((o_fd.tau_unclamped.cwiseAbs() - lim).maxCoeff(), 1e-6);
    EXPECT_LE((o_dmc.tau.cwiseAbs() - lim).maxCoeff(), 0.0);  // clamped for the drives
    dmc_excess = std::max(dmc_excess, (o_dmc.tau_unclamped.cwiseAbs() - lim).maxCoeff());
  }
  std::printf("[ humanoid ] disturbances: DMC max(|tau| - limit) %.2f N m (RD / FD within their limits)\n", dmc_excess);
}

TEST(NoMalloc, HumanoidControllerTicks) {
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  static HumanoidFdWbc fd(f.model, f.loops, f.params);
  static HumanoidRdWbc rd(f.model, f.loops, f.params);
  static HumanoidDmc dmc(f.model, f.loops, f.params);
  Vec<46> v = Vec<46>::Zero();
  v[3] = 0.3;
  auto ref = f.standing(f.q0);
  HumanoidWbcOutput out;
  long n = -1;
  int ok = 0;
  {
    NoMallocScope guard;
    for (int mode = 0; mode < 4; ++mode) {
      ref.mode = mode;
      ok += rd.tick(f.q0, v, ref, out) == wbc::WbcStatus::Ok;
      ok += fd.tick(f.q0, v, ref, out) == wbc::WbcStatus::Ok;
      ok += dmc.tick(f.q0, v, ref, out) == wbc::WbcStatus::Ok;
    }
    n = guard.allocations();
  }
  std::printf("[ nomalloc ] 12 humanoid controller ticks: %ld operator new calls, %d ok\n", n, ok);
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ok, 12);
}
}  // namespace test_humanoid_wbc
