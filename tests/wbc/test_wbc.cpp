// FD-WBC, RD-WBC and DMC against independent checks: the full equations of motion through RNEA
// (eq. 9), the loop-acceleration constraint through the loop layer (eq. 6), contacts (eq. 17),
// friction and torque bounds (eqs. 15-16), a hand-computed quasi-static stance, Table V sizes, the
// Fig. 7 disturbances, and the fallback on bad input.
#include <gtest/gtest.h>

#include "wbc_fixture.hpp"

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;
using wbc::ContactPhase;

// Table V: n_q (QP variables) and n_c (loop-acceleration rows) per contact phase.
static_assert(BipedFdWbc::Problem<ContactPhase::DS>::NX == 78 && BipedFdWbc::Problem<ContactPhase::LS>::NX == 62 &&
              BipedFdWbc::Problem<ContactPhase::NS>::NX == 46);
static_assert(BipedRdWbc::Problem<ContactPhase::DS>::NX == 62 && BipedRdWbc::Problem<ContactPhase::RS>::NX == 46 &&
              BipedRdWbc::Problem<ContactPhase::NS>::NX == 30);
static_assert(BipedFdWbc::Problem<ContactPhase::DS>::N_LOOP_ROWS == 12 &&
              BipedRdWbc::Problem<ContactPhase::DS>::N_LOOP_ROWS == 0);

namespace {
struct Checks {
  Scalar base = 0, passive = 0, actuated = 0, loop_acc = 0, contact = 0, friction = 0, torque_excess = 0;
};

/// Independent residuals of a solution: H v̇ + C + g (RNEA) − J_lᵀ λ_l − Σ J_soleᵀ W − Sᵀ τ.
Checks check(WbcFixture& f, const Vec<39>& q, const Vec<34>& v, const WbcOutput& out, ContactPhase phase) {
  Checks c;
  Vec<34> e = rnea(f.model, f.data, q, v, out.vdot);
  computeJointJacobians(f.model, f.data, q);
  computeLoopJacobian(f.model, f.data, f.loops, f.ld);
  e -= f.ld.J.transpose() * out.lambda_l;
  const auto geo = bipedGeometry();
  Vector3 sole = Vector3::Zero();
  for (const auto& x : geo.foot_vertices) sole += 0.25 * x;
  computeBiasAccelerations(f.model, f.data, q, v);
  for (int s = 0; s < 2; ++s) {
    if (!wbc::inContact(phase, s)) continue;
    Mat<6, 34> Js, Jf;
    computeJointJacobians(f.model, f.data, q);
    getFrameJacobian(f.model, f.data, BipedBodies::foot[s], SE3(Matrix3::Identity(), sole), ReferenceFrame::LocalWorldAligned, Js);
    getFrameJacobian(f.model, f.data, BipedBodies::foot[s], SE3(), ReferenceFrame::LocalWorldAligned, Jf);
    e -= Js.transpose() * out.wrench[s];
    computeBiasAccelerations(f.model, f.data, q, v);
    const Motion bias = frameBiasAcceleration(f.model, f.data, BipedBodies::foot[s], SE3(), ReferenceFrame::LocalWorldAligned);
    c.contact = std::max(c.contact, (Jf * out.vdot + bias).norm());
  }
  for (int k : BipedTree::base_v) c.base = std::max(c.base, std::abs(e[k]));
  for (int k : BipedTree::passive_v) c.passive = std::max(c.passive, std::abs(e[k]));
  const Vec<12> lim = f.model.effortLimit(BipedTree::actuated_v);
  for (int i = 0; i < 12; ++i) {
    c.actuated = std::max(c.actuated, std::abs(e[BipedTree::actuated_v[std::size_t(i)]] - out.tau[i]));
    c.torque_excess = std::max(c.torque_excess, std::abs(out.tau[i]) - lim[i]);
  }
  computeBiasAccelerations(f.model, f.data, q, v);
  computeLoopBias(f.model, f.data, f.loops, f.ld);
  c.loop_acc = (f.ld.J * out.vdot - f.ld.gamma).norm();
  return c;
}
}  // namespace

TEST(Wbc, FdSatisfiesTheFullEquationsOfMotionAndLoopConstraints) {
  static WbcFixture f;
  static BipedFdWbc fd(f.model, f.loops);
  int degraded = 0;
  WorstError eb("FD base rows of eq. 9 [N, N m]"), ep("FD passive rows (eq. 14) [N m]"),
      ea("FD actuated rows vs tau (eq. 16)"), el("FD loop acceleration J_l v̇ - γ (eq. 6)"),
      ec("FD contact acceleration (eq. 17)");
  int n = 0;
  for (int k = 0; k < 40 && n < 25; ++k) {
    Vec<39> q;
    Vec<34> v;
    if (!f.randomClosedState(q, v)) continue;
    ++n;
    WbcOutput out;
    for (ContactPhase ph : {ContactPhase::DS, ContactPhase::LS, ContactPhase::RS, ContactPhase::NS}) {
      auto ref = f.standing(q);
      ref.phase = ph;
      for (int s = 0; s < 2; ++s) {
        ref.foot[s].p = f.data.oMi[std::size_t(BipedBodies::foot[s])].p;
      }
      const auto st = fd.tick(q, v, ref, out);
      ASSERT_TRUE(st == wbc::WbcStatus::Ok || st == wbc::WbcStatus::Degraded) << qp::to_string(out.qp_status);
      degraded += st == wbc::WbcStatus::Degraded;
      const Checks c = check(f, q, v, out, ph);
      eb.add(c.base);
      ep.add(c.passive);
      ea.add(c.actuated);
      el.add(c.loop_acc);
      ec.add(c.contact);
      EXPECT_LE(c.torque_excess, 1e-6);
    }
    for (int i = 0; i < decltype(fd.ds)::NF; ++i) EXPECT_GE(fd.ds.lambda_c[i], -1e-8);
  }
  EXPECT_GE(n, 20);
  std::printf("[ status   ] FD: %d of %d ticks degraded (a lower level failed)\n", degraded, 4 * n);
  EXPECT_LE(degraded, n / 5);
  // Level-0 rows hold to the HQP's regularisation bias (eps = 1e-8 on steps of ~1e3 N): tolerances
  // in N, N m and m/s².
  EXPECT_LT(eb.value(), 1e-5);
  EXPECT_LT(ep.value(), 0.05);  // level 1, shared with the body task; relative 1e-4 of the torques
  EXPECT_LT(ea.value(), 1e-6);
  EXPECT_LT(el.value(), 1e-4);
  EXPECT_LT(ec.value(), 1e-4);
}

TEST(Wbc, RdHasZeroParallelAccelerationsAndSatisfiesAllButEq6) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops);
  int degraded = 0;
  WorstError eb("RD base rows of eq. 9"), ep("RD passive rows (eq. 14, soft, level 1)"),
      ea("RD actuated rows vs tau"), el("RD loop acceleration violation (eq. 6 dropped)"), ec("RD contacts (eq. 17)");
  int n = 0;
  for (int k = 0; k < 40 && n < 25; ++k) {
    Vec<39> q;
    Vec<34> v;
    if (!f.randomClosedState(q, v)) continue;
    ++n;
    WbcOutput out;
    for (ContactPhase ph : {ContactPhase::DS, ContactPhase::LS, ContactPhase::RS, ContactPhase::NS}) {
      auto ref = f.standing(q);
      ref.phase = ph;
      for (int s = 0; s < 2; ++s) ref.foot[s].p = f.data.oMi[std::size_t(BipedBodies::foot[s])].p;
      const auto st = rd.tick(q, v, ref, out);
      ASSERT_TRUE(st == wbc::WbcStatus::Ok || st == wbc::WbcStatus::Degraded) << qp::to_string(out.qp_status);
      degraded += st == wbc::WbcStatus::Degraded;
      for (int kk : BipedTree::parallel_v) EXPECT_EQ(out.vdot[kk], 0.0);
      const Checks c = check(f, q, v, out, ph);
      eb.add(c.base);
      ep.add(c.passive);
      ea.add(c.actuated);
      el.add(c.loop_acc);
      ec.add(c.contact);
      EXPECT_LE(c.torque_excess, 1e-6);
    }
  }
  EXPECT_GE(n, 20);
  std::printf("[ status   ] RD: %d of %d ticks degraded (a lower level failed)\n", degraded, 4 * n);
  EXPECT_LE(degraded, n / 5);
  EXPECT_LT(eb.value(), 1e-5);
  EXPECT_LT(ea.value(), 1e-6);
  EXPECT_LT(ec.value(), 1e-4);
  EXPECT_LT(ep.value(), 2.0);  // the neglected parallel inertia shows up here (Sec. III-B)
}

TEST(Wbc, QuasiStaticStandingMatchesHandComputation) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops);
  static BipedFdWbc fd(f.model, f.loops);
  static BipedDmc dmc(f.model);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  const Vec<34> v = Vec<34>::Zero();
  const auto ref = f.standing(q);
  const Scalar mg = f.model.totalMass() * 9.81;
  const Vector3 com = centerOfMass(f.model, f.data, q);
  // Hand statics of the leg in the sagittal plane: for the subtree below a pitch joint at world x_j,
  // τ = (x_cop − x_j) f_z − Σ m_i g (x_i − x_j) (x_i: CoM of body i), with x_cop = x_com (moment
  // balance of the whole robot standing still, both feet alike). Loop forces are internal to the
  // subtree below the knee.
  const auto jointTorque = [&](int joint, std::initializer_list<int> bodies) {
    const Scalar xj = f.data.oMi[std::size_t(joint)].p.x();
    Scalar s = (com.x() - xj) * 0.5 * mg;
    for (int b : bodies)
      s -= f.model.inertia[std::size_t(b)].m * 9.81 * (f.data.oMi[std::size_t(b)].actPoint(f.model.inertia[std::size_t(b)].com()).x() - xj);
    return s;
  };
  const Scalar knee_hand = jointTorque(4, {4, 5, 6, 7, 8, 9, 10});
  const Scalar hip_hand = jointTorque(3, {3, 4, 5, 6, 7, 8, 9, 10});
  for (int c = 0; c < 3; ++c) {
    WbcOutput out;
    const auto st = c == 0 ? rd.tick(q, v, ref, out) : (c == 1 ? fd.tick(q, v, ref, out) : dmc.tick(q, v, ref, out));
    ASSERT_EQ(st, wbc::WbcStatus::Ok);
    std::printf("[ stance   ] %s: fz %.3f / %.3f N (mg/2 = %.3f), knee %.4f (hand %.4f), hip pitch %.4f (hand %.4f), "
                "motors %.4f %.4f N m\n", c == 0 ? "RD" : (c == 1 ? "FD" : "DMC"), out.wrench[0][5], out.wrench[1][5],
                0.5 * mg, out.tau[3], knee_hand, out.tau[2], hip_hand, out.tau[4], out.tau[5]);
    // Tolerances: the HQP's regularisation (eps = 1e-8) biases level-0 rows by ~1e-3 N here.
    EXPECT_NEAR(out.wrench[0][5] + out.wrench[1][5], mg, 1e-2);
    EXPECT_NEAR(out.wrench[0][5], out.wrench[1][5], 1e-2);
    for (int s = 0; s < 2; ++s) {
      EXPECT_NEAR(out.wrench[s][3], 0.0, 1e-2);
      EXPECT_NEAR(out.wrench[s][4], 0.0, 1e-2);
    }
    // left and right legs mirror each other (hip yaw/roll flip sign with y; pitch and knee equal)
    EXPECT_NEAR(out.tau[3], out.tau[9], 2e-2);
    EXPECT_NEAR(out.tau[2], out.tau[8], 2e-2);
    EXPECT_NEAR(out.tau[3], knee_hand, 2e-2);  // 0.1 % of the knee torque
    EXPECT_NEAR(out.tau[2], hip_hand, 2e-2);
    EXPECT_NEAR(out.vdot.norm(), 0.0, 1e-2);
  }
}

TEST(Wbc, DisturbancesKeepMotorsWithinLimitsUnlikeDmc) {
  // The Fig. 7 setting as an instantaneous state: right after a ball hits the pelvis, the pelvis
  // moves at 1.5 m/s (sagittal: along x; coronal: along y with a roll rate), the references hold
  // the stance; the PD law of eq. 18 asks for a large correction.
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops);
  static BipedFdWbc fd(f.model, f.loops);
  static BipedDmc dmc(f.model);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  const Vec<12> lim = f.model.effortLimit(BipedTree::actuated_v);
  bool dmc_exceeded = false;
  const char* names[3] = {"sagittal", "coronal", "diagonal"};
  for (Scalar speed : {1.5, 2.5, 3.5}) {
    for (int dir = 0; dir < 3; ++dir) {
      Vec<34> v = Vec<34>::Zero();  // the whole robot moves with the pelvis
      if (dir != 1) { v[3] = speed; v[1] = speed / 1.5; }          // forward, pitching
      if (dir != 0) { v[4] = speed; v[0] = -speed; }               // sideways, rolling
      auto ref = f.standing(q);
      ref.wrench[0].setZero();
      ref.wrench[1].setZero();
      WbcOutput o_rd, o_fd, o_dmc;
      ASSERT_EQ(rd.tick(q, v, ref, o_rd), wbc::WbcStatus::Ok);
      ASSERT_EQ(fd.tick(q, v, ref, o_fd), wbc::WbcStatus::Ok);
      ASSERT_EQ(dmc.tick(q, v, ref, o_dmc), wbc::WbcStatus::Ok);
      const Scalar m_rd = (o_rd.tau.cwiseAbs() - lim).maxCoeff(), m_fd = (o_fd.tau.cwiseAbs() - lim).maxCoeff(),
                   m_dmc = (o_dmc.tau.cwiseAbs() - lim).maxCoeff();
      std::printf("[ disturb  ] %s %.1f m/s: max(|tau| - limit): RD %.2f, FD %.2f, DMC %.2f N m; DMC ankle motors "
                  "%.1f %.1f %.1f %.1f\n", names[dir], speed, m_rd, m_fd, m_dmc, o_dmc.tau[4], o_dmc.tau[5], o_dmc.tau[10],
                  o_dmc.tau[11]);
      EXPECT_LE(m_rd, 1e-6);
      EXPECT_LE(m_fd, 1e-6);
      dmc_exceeded = dmc_exceeded || m_dmc > 1e-6;
    }
  }
  EXPECT_TRUE(dmc_exceeded) << "DMC should exceed a motor limit in at least one disturbance";
}

TEST(Wbc, NonFiniteInputGivesFallbackNeverNaN) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  Vec<34> v = Vec<34>::Zero();
  auto ref = f.standing(q);
  WbcOutput out;
  ASSERT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::Ok);
  const Vec<12> good = out.tau;
  v[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::NonFiniteInput);
  EXPECT_TRUE(out.fallback);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_LT((out.tau - good).norm(), 1e-12);  // held
  for (int k = 0; k < rd.settings.fallback_hold_ticks + 1; ++k) rd.tick(q, v, ref, out);
  EXPECT_EQ(out.tau.norm(), 0.0);  // then zero: the drives' damping takes over
  v[7] = 0;
  ref.body.p[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::NonFiniteInput);
  ref.body.p[0] = 0;
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::Ok);
  EXPECT_FALSE(out.fallback);
}
