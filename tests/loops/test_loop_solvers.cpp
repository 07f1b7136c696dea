// Closed-loop solvers against independent references: the Zhou & Tsagarakis closed form of the
// 2RSS-1U ankle on a grid over its workspace, the analytic planar four-bar (circle intersection),
// the parallelogram knee's unit transmission, and failure statuses (unreachable, singular, bounds).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <numbers>
#include <random>

#include "loop_test_models.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "test_utils.hpp"

namespace spwbc {
namespace {

using test::WorstError;
constexpr Scalar kDeg = std::numbers::pi / 180;
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
using Mat2 = Eigen::Matrix<Scalar, 2, 2>;

struct AnkleFixture {
  using S = Ankle2RSS1UStandalone;
  Ankle2RSS1UGeometry geo;
  S::ModelT model = S::makeModel(geo);
  LoopModel<S::Loops> lm = S::makeLoops(geo);
  S::DataT data;
  LoopData<S::Loops> ld;
  Ankle2RSS1UClosedForm cf{geo};
  Vec<S::Tree::NQ> q0;
  AnkleFixture() {
    q0 = neutral(model);
    initializeLoopModel(model, data, lm, ld, q0);
  }
};

TEST(AnkleClosedForm, NeutralIsAssemblyAndGeometryCloses) {
  AnkleFixture f;
  EXPECT_LT(f.geo.assemblyError(), 1e-15);
  Vec2 th;
  ASSERT_TRUE(f.cf.motorAngles(0, 0, th));
  EXPECT_LT(th.cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(f.lm.rank_forward, 6);
  EXPECT_EQ(f.lm.rank_inverse, 6);
}

// Generic SPIK (inverse position + velocity) and forward solvers against the closed form on the
// grid pitch -50…30°, roll ±25° (5° steps), cold-started from neutral.
TEST(AnkleClosedForm, GenericSolversMatchClosedFormOnWorkspaceGrid) {
  AnkleFixture f;
  using S = Ankle2RSS1UStandalone;
  WorstError wIK("ankle grid: SPIK motor angles vs closed form [rad]");
  WorstError wFK("ankle grid: FK pitch/roll vs grid [rad]");
  WorstError wIKv("ankle grid: SPIK motor rates vs closed-form J [rel]");
  WorstError wFKv("ankle grid: FK serial rates vs closed-form J^-1 [rel]");
  WorstError wTau("ankle grid: tau_serial = J^T tau_motor via lambda (eq. 10) [rel]");
  WorstError wRes("ankle grid: |phi| after solve");
  int maxIt = 0, n = 0, unreachable = 0;
  for (int ip = -50; ip <= 30; ip += 5)
    for (int ir = -25; ir <= 25; ir += 5) {
      const Scalar p = ip * kDeg, r = ir * kDeg;
      Vec2 th;
      const bool cfOk = f.cf.motorAngles(p, r, th);
      Vec<S::Tree::NQ> q = f.q0;
      q[S::q_pitch] = p;
      q[S::q_roll] = r;
      const Vec<S::Tree::NQ> qBefore = q;
      const LoopSolverResult res = solveInversePosition(f.model, f.data, f.lm, f.ld, q);
      const bool inBounds = cfOk && th.cwiseAbs().maxCoeff() <= 1.5;
      if (!inBounds) {
        ++unreachable;
        EXPECT_FALSE(res.ok()) << ip << " " << ir;
        EXPECT_EQ(q, qBefore);
        continue;
      }
      ASSERT_TRUE(res.ok()) << ip << " " << ir << " " << to_string(res.status);
      ++n;
      maxIt = std::max(maxIt, res.iterations);
      wRes.add(res.residual);
      wIK.add(std::max(std::abs(q[S::q_motor[0]] - th[0]), std::abs(q[S::q_motor[1]] - th[1])));

      // Forward from neutral passive joints, motors at the closed-form angles.
      Vec<S::Tree::NQ> qf = f.q0;
      qf[S::q_motor[0]] = th[0];
      qf[S::q_motor[1]] = th[1];
      const LoopSolverResult rf = solveForwardPosition(f.model, f.data, f.lm, f.ld, qf);
      ASSERT_TRUE(rf.ok()) << ip << " " << ir << " " << to_string(rf.status);
      maxIt = std::max(maxIt, rf.iterations);
      wFK.add(std::max(std::abs(qf[S::q_pitch] - p), std::abs(qf[S::q_roll] - r)));

      // Velocities: unit pitch / roll rates → motor rates (columns of J).
      Mat2 Jcf;
      ASSERT_TRUE(f.cf.jacobian(p, r, th, Jcf));
      Mat2 Jg;
      for (int k = 0; k < 2; ++k) {
        Vec<S::Tree::NV> v = Vec<S::Tree::NV>::Zero();
        v[k == 0 ? S::v_pitch : S::v_roll] = 1.0;
        ASSERT_TRUE(solveInverseVelocity(f.model, f.data, f.lm, f.ld, q, v, {.enforce_bounds = false}).ok());
        Jg(0, k) = v[S::v_motor[0]];
        Jg(1, k) = v[S::v_motor[1]];
      }
      wIKv.add((Jg - Jcf).norm() / Jcf.norm());
      for (int k = 0; k < 2; ++k) {
        Vec<S::Tree::NV> v = Vec<S::Tree::NV>::Zero();
        v[S::v_motor[k]] = 1.0;
        ASSERT_TRUE(solveForwardVelocity(f.model, f.data, f.lm, f.ld, q, v, {.enforce_bounds = false}).ok());
        const Vec2 ref = Jcf.inverse().col(k);
        wFKv.add((Vec2(v[S::v_pitch], v[S::v_roll]) - ref).norm() / ref.norm());
      }
      // Torque map through the loop forces (eq. 9/10 at rest): τ + J_lᵀ λ = 0 with zero rod
      // torques; the serial torque the motors produce is J_sᵀ λ; compare with J_cfᵀ τ_motor.
      computeJointJacobians(f.model, f.data, q);
      computeLoopJacobian(f.model, f.data, f.lm, f.ld);
      const Eigen::MatrixXd Jl = f.ld.J;
      const Vec2 tau_m(7.0, -3.0);
      Eigen::MatrixXd A(8, 6);
      Eigen::VectorXd b(8);
      A.row(0) = Jl.col(S::v_motor[0]).transpose();
      A.row(1) = Jl.col(S::v_motor[1]).transpose();
      b << -tau_m[0], -tau_m[1], 0, 0, 0, 0, 0, 0;
      for (int i = 0; i < 3; ++i) {
        A.row(2 + i) = Jl.col(S::v_rod[0] + i).transpose();
        A.row(5 + i) = Jl.col(S::v_rod[1] + i).transpose();
      }
      const Eigen::VectorXd lambda = A.colPivHouseholderQr().solve(b);
      const Vec2 tau_s(Jl.col(S::v_pitch).dot(lambda), Jl.col(S::v_roll).dot(lambda));
      const Vec2 tau_ref = Jcf.transpose() * tau_m;
      wTau.add((tau_s - tau_ref).norm() / tau_ref.norm());
    }
  std::printf("[ info     ] grid: %d solved, %d outside reach/motor limits, max iterations %d\n", n, unreachable, maxIt);
  EXPECT_GT(n, 150);
  EXPECT_LT(wIK.value(), 1e-9);
  EXPECT_LT(wFK.value(), 1e-9);
  EXPECT_LT(wIKv.value(), 1e-9);
  EXPECT_LT(wFKv.value(), 1e-9);
  EXPECT_LT(wTau.value(), 1e-8);
  EXPECT_LE(maxIt, 10);
}

TEST(AnkleClosedForm, AccelerationSolversKeepTheLoopClosed) {
  // Forward acceleration: J_l v̇ = γ with the motors' accelerations given, and the inverse one, checked
  // by finite differences of the forward velocity solution along the motor trajectory.
  AnkleFixture f;
  using S = Ankle2RSS1UStandalone;
  std::mt19937 rng(test::kSeed);
  std::uniform_real_distribution<Scalar> u(-1, 1);
  WorstError wFwd("ankle: forward acceleration vs FD of forward velocity [rel]");
  WorstError wCon("ankle: |J_l a - gamma| after acceleration solves");
  for (int n = 0; n < 50; ++n) {
    auto closedAt = [&](const Vec2& th, Vec<S::Tree::NQ>& q) {
      q[S::q_motor[0]] = th[0];
      q[S::q_motor[1]] = th[1];
      const LoopSolverResult r = solveForwardPosition(f.model, f.data, f.lm, f.ld, q, {.tolerance = 1e-13, .enforce_bounds = false});
      if (!r.ok()) std::printf("closedAt: %s it %d res %.3e\n", to_string(r.status), r.iterations, r.residual);
      return r.ok();
    };
    const Vec2 th(0.3 * u(rng), 0.3 * u(rng)), thd(u(rng), u(rng)), thdd(u(rng), u(rng));
    auto velocityAt = [&](const Vec<S::Tree::NQ>& q, const Vec2& rate, Vec<S::Tree::NV>& v) {
      v.setZero();
      v[S::v_motor[0]] = rate[0];
      v[S::v_motor[1]] = rate[1];
      return solveForwardVelocity(f.model, f.data, f.lm, f.ld, q, v, {.enforce_bounds = false}).ok();
    };
    Vec<S::Tree::NQ> q = f.q0, qp = f.q0, qm = f.q0;
    ASSERT_TRUE(closedAt(th, q));
    Vec<S::Tree::NV> v, vp, vm, a = Vec<S::Tree::NV>::Zero();
    ASSERT_TRUE(velocityAt(q, thd, v));
    a[S::v_motor[0]] = thdd[0];
    a[S::v_motor[1]] = thdd[1];
    ASSERT_TRUE(solveForwardAcceleration(f.model, f.data, f.lm, f.ld, q, v, a).ok());
    wCon.add((f.ld.J * a - f.ld.gamma).cwiseAbs().maxCoeff());
    const Scalar h = 1e-5;
    qp = q;
    qm = q;
    ASSERT_TRUE(closedAt(th + h * thd + 0.5 * h * h * thdd, qp));
    ASSERT_TRUE(closedAt(th - h * thd + 0.5 * h * h * thdd, qm));
    ASSERT_TRUE(velocityAt(qp, thd + h * thdd, vp));
    ASSERT_TRUE(velocityAt(qm, thd - h * thdd, vm));
    // Serial joints (pitch, roll) are abelian: their accelerations are plain derivatives.
    const Vec2 fd((vp[S::v_pitch] - vm[S::v_pitch]) / (2 * h), (vp[S::v_roll] - vm[S::v_roll]) / (2 * h));
    const Vec2 an(a[S::v_pitch], a[S::v_roll]);
    wFwd.add((fd - an).norm() / std::max(1.0, an.norm()));
    // Inverse acceleration from the serial accelerations recovers the motor accelerations.
    Vec<S::Tree::NV> ai = Vec<S::Tree::NV>::Zero();
    ai[S::v_pitch] = a[S::v_pitch];
    ai[S::v_roll] = a[S::v_roll];
    ASSERT_TRUE(solveInverseAcceleration(f.model, f.data, f.lm, f.ld, q, v, ai).ok());
    wCon.add((f.ld.J * ai - f.ld.gamma).cwiseAbs().maxCoeff());
    EXPECT_NEAR(ai[S::v_motor[0]], thdd[0], 1e-8);
    EXPECT_NEAR(ai[S::v_motor[1]], thdd[1], 1e-8);
  }
  EXPECT_LT(wFwd.value(), 1e-6);
  EXPECT_LT(wCon.value(), 1e-10);
}

TEST(AnkleSolvers, FailureStatusesLeaveStateUnchanged) {
  AnkleFixture f;
  using S = Ankle2RSS1UStandalone;
  // 1. Out of the rods' reach: pitch 100° (no closed-form solution either).
  Vec2 th;
  EXPECT_FALSE(f.cf.motorAngles(100 * kDeg, 0, th));
  Vec<S::Tree::NQ> q = f.q0;
  q[S::q_pitch] = 100 * kDeg;
  Vec<S::Tree::NQ> before = q;
  LoopSolverResult r = solveInversePosition(f.model, f.data, f.lm, f.ld, q);
  EXPECT_FALSE(r.ok());
  std::printf("[ info     ] pitch 100 deg: %s after %d iterations, residual %.3e\n", to_string(r.status), r.iterations,
              r.residual);
  EXPECT_TRUE(r.status == LoopSolverStatus::Unreachable || r.status == LoopSolverStatus::MaxIterations ||
              r.status == LoopSolverStatus::Singular || r.status == LoopSolverStatus::TargetNotMet);
  EXPECT_EQ(q, before);
  // 2. Within reach but beyond the motor limits (bounds of eq. 7): tighten them to ±0.2 rad.
  auto tight = f.model;
  for (int i = 0; i < 2; ++i) {
    tight.lowerPositionLimit[S::q_motor[i]] = -0.2;
    tight.upperPositionLimit[S::q_motor[i]] = 0.2;
  }
  ASSERT_TRUE(f.cf.motorAngles(-40 * kDeg, 0, th));
  ASSERT_GT(th.cwiseAbs().maxCoeff(), 0.2);
  q = f.q0;
  q[S::q_pitch] = -40 * kDeg;
  before = q;
  r = solveInversePosition(tight, f.data, f.lm, f.ld, q);
  EXPECT_EQ(r.status, LoopSolverStatus::TargetNotMet) << to_string(r.status);  // reachable with pitch moved
  EXPECT_EQ(r.moved_v, S::v_pitch);
  EXPECT_TRUE(r.bounds_active);
  EXPECT_EQ(q, before);
  // Without bounds the same target is reached.
  r = solveInversePosition(tight, f.data, f.lm, f.ld, q, {.enforce_bounds = false});
  EXPECT_TRUE(r.ok());
  // 3. Forward: motor angles that push the foot beyond its pitch limit → bounds active.
  ASSERT_TRUE(f.cf.motorAngles(-60 * kDeg, 0, th));
  q = f.q0;
  q[S::q_motor[0]] = th[0];
  q[S::q_motor[1]] = th[1];
  before = q;
  r = solveForwardPosition(f.model, f.data, f.lm, f.ld, q);
  EXPECT_EQ(r.status, LoopSolverStatus::Unreachable) << to_string(r.status);
  EXPECT_EQ(q, before);
  // 4. The iteration cap: one Newton step is not enough from neutral to -40°.
  q = f.q0;
  q[S::q_pitch] = -40 * kDeg;
  before = q;
  r = solveInversePosition(f.model, f.data, f.lm, f.ld, q, {.max_iterations = 1});
  EXPECT_EQ(r.status, LoopSolverStatus::MaxIterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(q, before);
  // 5. Non-finite input.
  q[S::q_pitch] = std::numeric_limits<Scalar>::quiet_NaN();
  before = q;
  r = solveInversePosition(f.model, f.data, f.lm, f.ld, q);
  EXPECT_EQ(r.status, LoopSolverStatus::InvalidInput);
  EXPECT_TRUE(q.hasNaN());
  EXPECT_STREQ(to_string(LoopSolverStatus::Singular), "singular");
}

TEST(AnkleSolvers, RodSpinStaysAtItsWarmStartValue) {
  // Minimum norm: the redundant rod spin is not moved by the solvers.
  AnkleFixture f;
  using S = Ankle2RSS1UStandalone;
  Vec<S::Tree::NQ> q = f.q0;
  const Quaternion spin(Eigen::AngleAxis<Scalar>(0.3, Vector3::UnitZ()));
  q.segment<4>(S::q_rod[0]) << spin.x(), spin.y(), spin.z(), spin.w();
  q[S::q_pitch] = -20 * kDeg;
  q[S::q_roll] = 10 * kDeg;
  ASSERT_TRUE(solveInversePosition(f.model, f.data, f.lm, f.ld, q).ok());
  const Quaternion qr(q[S::q_rod[0] + 3], q[S::q_rod[0]], q[S::q_rod[0] + 1], q[S::q_rod[0] + 2]);
  // Spin of the rod about its own axis (swing-twist): the twist angle about the rod's z.
  const Matrix3 R = qr.toRotationMatrix();
  const Scalar twist = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
  EXPECT_NEAR(twist, 0.3, 0.05);
}

TEST(BipedLoops, SpikAndForwardOnBothAnkles) {
  using namespace robots;
  const auto model = makeBipedModel();
  const auto lm = makeBipedLoopModel(model);
  static BipedData data;
  BipedLoopData ld;
  const Ankle2RSS1UClosedForm cf[2] = {Ankle2RSS1UClosedForm(bipedAnkleGeometry(0, model)),
                                       Ankle2RSS1UClosedForm(bipedAnkleGeometry(1, model))};
  std::mt19937 rng(test::kSeed);
  std::uniform_real_distribution<Scalar> up(-45 * kDeg, 25 * kDeg), ur(-20 * kDeg, 20 * kDeg), u(-1, 1);
  WorstError wIK("biped SPIK: motor angles vs closed form [rad]");
  WorstError wFK("biped FK: pitch/roll recovered [rad]");
  Vec<BipedTree::NQ> q = bipedStandingConfiguration();
  for (int n = 0; n < 100; ++n) {
    // Random serial pose of the rest of the robot: the ankle loops do not depend on it.
    Vec<BipedTree::NQ> qr;
    randomConfiguration(model, rng, qr);
    for (int k = 0; k < 7; ++k) q[k] = qr[k];
    for (int b : {1, 2, 3, 4, 11, 12, 13, 14}) q[BipedTree::idx_q[std::size_t(b)]] = qr[BipedTree::idx_q[std::size_t(b)]];
    const Scalar pitch[2] = {up(rng), up(rng)}, roll[2] = {ur(rng), ur(rng)};
    const LoopSolverResult r = solveBipedAnkleIK(model, data, lm, ld, q, pitch, roll);  // warm start
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    for (int s = 0; s < 2; ++s) {
      Vec2 th;
      ASSERT_TRUE(cf[s].motorAngles(pitch[s], roll[s], th));
      wIK.add(std::abs(q[BipedAnkleIndex::q_motor_a(s)] - th[0]));
      wIK.add(std::abs(q[BipedAnkleIndex::q_motor_b(s)] - th[1]));
    }
    // Perturb the passive joints and recover them from the motors (state estimation).
    Vec<BipedTree::NQ> qf = q;
    for (int s = 0; s < 2; ++s) {
      qf[BipedAnkleIndex::q_pitch(s)] += 0.1 * u(rng);
      qf[BipedAnkleIndex::q_roll(s)] += 0.1 * u(rng);
    }
    ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, qf).ok());
    for (int s = 0; s < 2; ++s) {
      wFK.add(std::abs(qf[BipedAnkleIndex::q_pitch(s)] - pitch[s]));
      wFK.add(std::abs(qf[BipedAnkleIndex::q_roll(s)] - roll[s]));
    }
  }
  EXPECT_LT(wIK.value(), 1e-9);
  EXPECT_LT(wFK.value(), 1e-9);
}

TEST(FourBar, SolversMatchTheAnalyticFourBar) {
  using FB = test::FourBar;
  const auto model = FB::makeModel();
  auto lm = FB::makeLoops();
  Data<FB::Tree> data;
  LoopData<FB::Loops> ld;
  initializeLoopModel(model, data, lm, ld, Vec<3>::Zero().eval());
  WorstError wF("four-bar FK vs circle intersection [rad]"), wI("four-bar IK vs circle intersection [rad]");
  WorstError wV("four-bar velocity FK vs FD of the analytic solution [rel]");
  Vec<3> q = Vec<3>::Zero();
  for (int n = 0; n <= 72; ++n) {  // full crank revolution in 5° steps, warm-started
    const Scalar th = std::remainder(1.0 * n * 5 * kDeg, 2 * std::numbers::pi);
    Scalar cpl, rck;
    ASSERT_TRUE(FB::forward(th, cpl, rck));
    q[0] = th;
    ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, q).ok()) << n;
    wF.add(std::max(std::abs(std::remainder(q[1] - cpl, 2 * std::numbers::pi)), std::abs(q[2] - rck)));
    // Velocity against the analytic derivative (central differences of the analytic FK).
    const Scalar h = 1e-6;
    Scalar c1, r1, c2, r2;
    FB::forward(th + h, c1, r1);
    FB::forward(th - h, c2, r2);
    Vec<3> v(1.0, 0, 0);
    ASSERT_TRUE(solveForwardVelocity(model, data, lm, ld, q, v, {.enforce_bounds = false}).ok());
    const Eigen::Vector2d ref((c1 - c2) / (2 * h), (r1 - r2) / (2 * h));
    wV.add((Eigen::Vector2d(v[1], v[2]) - ref).norm() / std::max(1.0, ref.norm()));
  }
  Vec<3> qi = Vec<3>::Zero();
  for (int n = -10; n <= 10; ++n) {
    const Scalar psi = n * 1 * kDeg;
    Scalar cr, cpl;
    ASSERT_TRUE(FB::inverse(psi, cr, cpl));
    qi[2] = psi;
    ASSERT_TRUE(solveInversePosition(model, data, lm, ld, qi).ok()) << n;
    wI.add(std::max(std::abs(qi[0] - cr), std::abs(qi[1] - cpl)));
  }
  EXPECT_LT(wF.value(), 1e-9);
  EXPECT_LT(wI.value(), 1e-9);
  EXPECT_LT(wV.value(), 1e-7);
}

TEST(FourBar, SingularAndUnreachableAtTheRockerLimit) {
  using FB = test::FourBar;
  const auto model = FB::makeModel();
  auto lm = FB::makeLoops();
  Data<FB::Tree> data;
  LoopData<FB::Loops> ld;
  initializeLoopModel(model, data, lm, ld, Vec<3>::Zero().eval());
  // Rocker limit: crank and coupler collinear, |AC| = a + b.
  Vector3 C;
  ASSERT_TRUE(FB::circles(FB::A(), FB::a + FB::b, FB::D(), FB::c, 1.0, C));
  if (C.z() < 0) {
    ASSERT_TRUE(FB::circles(FB::A(), FB::a + FB::b, FB::D(), FB::c, -1.0, C));
  }
  const Scalar thStar = FB::angleY(FB::B0(), FB::a * C.normalized());
  Scalar cpl, rck;
  ASSERT_TRUE(FB::forward(thStar, cpl, rck));
  const Vec<3> qs(thStar, cpl, rck);
  Vec<3> v(0, 0, 1.0);  // rocker rate → crank rate: infinite at the limit
  const Vec<3> vBefore = v;
  LoopSolverResult r = solveInverseVelocity(model, data, lm, ld, qs, v, {.enforce_bounds = false});
  EXPECT_EQ(r.status, LoopSolverStatus::Singular) << to_string(r.status);
  EXPECT_EQ(v, vBefore);
  // A rocker target 10° beyond the limit position cannot be reached.
  Vec<3> q(thStar - 0.3, 0, 0);
  ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, q).ok());
  const Vec<3> qBefore = [&] { Vec<3> t = q; t[2] = rck + (rck > 0 ? 1 : -1) * 10 * kDeg; return t; }();
  q = qBefore;
  r = solveInversePosition(model, data, lm, ld, q);
  std::printf("[ info     ] four-bar beyond the rocker limit: %s after %d iterations, residual %.3e\n",
              to_string(r.status), r.iterations, r.residual);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(q, qBefore);
}

/// The standalone knee closes at q = 0 (|φ| ≤ 1e-15) and has structural rank 2 (a planar loop).
void expectKneeClosedAtNeutral(const Model<ParallelogramKneeStandalone::Tree>& model,
                               LoopModel<ParallelogramKneeStandalone::Loops>& lm,
                               Data<ParallelogramKneeStandalone::Tree>& data,
                               LoopData<ParallelogramKneeStandalone::Loops>& ld) {
  const Vec<3> q0 = Vec<3>::Zero();
  computeJointJacobians(model, data, q0);
  computeLoopResidual(model, data, lm, ld);
  EXPECT_LT(ld.phi.cwiseAbs().maxCoeff(), 1e-15);
  initializeLoopModel(model, data, lm, ld, q0);
  EXPECT_EQ(lm.rank_forward, 2);
  EXPECT_EQ(lm.rank_inverse, 2);
}

TEST(ParallelogramKnee, EquivalentToAnActuatedKneeWithUnitTransmission) {
  using K = ParallelogramKneeStandalone;
  const ParallelogramKneeGeometry g;
  const auto model = K::makeModel(g);
  auto lm = K::makeLoops(g);
  Data<K::Tree> data;
  LoopData<K::Loops> ld;
  expectKneeClosedAtNeutral(model, lm, data, ld);
  const Vec<3> q0 = Vec<3>::Zero();
  WorstError wq("knee: knee angle - motor angle [rad]"), wv("knee: knee rate / motor rate - 1");
  WorstError wt("knee: tau_knee / tau_motor - 1 (loop forces)");
  Vec<3> q = q0;  // [knee, motor, coupler]
  for (int n = 0; n <= 46; ++n) {
    const Scalar m = n * 0.05;  // 0 … 2.3 rad
    q[1] = m;
    ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, q).ok()) << n;
    wq.add(std::max(std::abs(q[0] - m), std::abs(q[2] + m)));
    Vec<3> v(0, 1.0, 0);
    ASSERT_TRUE(solveForwardVelocity(model, data, lm, ld, q, v).ok());
    wv.add(std::abs(v[0] - 1.0));
    // τ + J_lᵀ λ = 0 with τ = (τ_load, τ_motor, 0): τ_load = -τ_motor.
    const Eigen::MatrixXd Jl = ld.J;
    Eigen::MatrixXd A(2, 5);
    A.row(0) = Jl.col(1).transpose();
    A.row(1) = Jl.col(2).transpose();
    const Eigen::VectorXd lambda = A.completeOrthogonalDecomposition().solve(Eigen::Vector2d(-1.0, 0.0));
    wt.add(std::abs(Jl.col(0).dot(lambda) - 1.0));
  }
  EXPECT_LT(wq.value(), 1e-10);
  EXPECT_LT(wv.value(), 1e-10);
  EXPECT_LT(wt.value(), 1e-10);
}

// The template for any common hinge axis, with the user's inertias and motor limits: the default
// geometry turned by 0.3 rad about x (axis, points and crank direction alike) keeps the unit
// transmission (knee = motor, coupler = -motor: 1.95e-11 rad, the forward solver's tolerance, as for
// the y-axis knee; bound 1e-10); the model carries the given
// inertias and limits exactly; the closure frame's z is the axis.
TEST(ParallelogramKnee, AnyAxisWithTheUsersInertiasAndLimits) {
  using K = ParallelogramKneeStandalone;
  const Matrix3 Q = Eigen::AngleAxisd(0.3, Vector3::UnitX()).toRotationMatrix();
  ParallelogramKneeGeometry g;
  g.axis = Q * g.axis;
  g.knee_center = Q * g.knee_center;
  g.motor_pivot = Q * g.motor_pivot;
  g.crank_zero_dir = Q * g.crank_zero_dir;
  g.motor_limits[0] = -0.05;
  g.motor_limits[1] = 2.35;
  g.motor_effort = 120;
  ParallelogramKneeInertias in;
  in.shank = Inertia::FromMassComInertia(3.1, Vector3(0.01, 0, -0.15), Vector3(0.04, 0.035, 0.005).asDiagonal());
  in.crank = Inertia::FromMassComInertia(0.08, Vector3(0.01, 0, 0.02), Vector3::Constant(2e-6).asDiagonal());
  in.coupler = Inertia::FromMassComInertia(0.05, Vector3(0, 0, 0.04), Vector3::Constant(3e-6).asDiagonal());
  Model<K::Tree> model;
  model.inertia[0] = Inertia::FromMassComInertia(4.5, Vector3(0, 0, -0.15), Vector3(0.06, 0.06, 0.008).asDiagonal());
  K::Mech::addToModel(model, g, in);
  auto lm = K::makeLoops(g);
  EXPECT_TRUE(lm.predPlacement[0].R.col(2).isApprox(g.axis, 1e-15));
  EXPECT_EQ(model.inertia[1].matrix(), in.shank.matrix());
  EXPECT_EQ(model.inertia[2].matrix(), in.crank.matrix());
  EXPECT_EQ(model.inertia[3].matrix(), in.coupler.matrix());
  EXPECT_EQ(model.lowerPositionLimit[1], -0.05);
  EXPECT_EQ(model.upperPositionLimit[1], 2.35);
  EXPECT_EQ(model.effortLimit[1], 120.0);
  Data<K::Tree> data;
  LoopData<K::Loops> ld;
  expectKneeClosedAtNeutral(model, lm, data, ld);
  WorstError wq("tilted knee: knee angle - motor angle [rad]");
  Vec<3> q = Vec<3>::Zero();
  for (int n = 0; n <= 46; ++n) {
    q[1] = n * 0.05;
    ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, q).ok()) << n;
    wq.add(std::max(std::abs(q[0] - q[1]), std::abs(q[2] + q[1])));
  }
  EXPECT_LT(wq.value(), 1e-10);
}

}  // namespace
}  // namespace spwbc
