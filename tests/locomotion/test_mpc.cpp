// Centroidal MPC (centroidal_mpc.hpp, M1-M9): prediction vs forward integration (of the linear
// model it uses, and of the nonlinear rigid body), standing equilibrium, fallback statuses.
#include <gtest/gtest.h>

#include "spwbc/locomotion/centroidal_mpc.hpp"
#include "srb_sim.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_mpc {

using namespace spwbc;
using namespace spwbc::locomotion;

namespace {

constexpr int kN = 10;
using Mpc = CentroidalMpc<kN>;

SrbModel testModel() {
  SrbModel m;
  m.mass = 60.0;
  m.inertia << 4.0, 0.05, -0.1, 0.05, 3.5, 0.02, -0.1, 0.02, 1.2;
  m.com_in_body = Vector3(0.01, 0.0, 0.05);
  return m;
}

/// Standing biped: soles at (0.03, +-0.1, 0), CoM above their middle, x_ref = x0.
MpcInput<kN> standingInput(const Vector3& c0) {
  MpcInput<kN> in;
  in.x0.setZero();
  in.x0.segment<3>(3) = c0;
  for (int k = 0; k < kN; ++k) {
    in.x_ref[std::size_t(k)] = in.x0;
    for (int s = 0; s < 2; ++s) {
      in.contact[std::size_t(k)][std::size_t(s)] = true;
      in.foot[std::size_t(k)][std::size_t(s)] = Vector3(0.03, s == 0 ? 0.1 : -0.1, 0.0);
      in.foot_yaw[std::size_t(k)][std::size_t(s)] = 0.0;
    }
  }
  return in;
}

/// A moving, yawed, rolling start on a walking contact plan: DS, then LS (right foot swinging),
/// then the right foot lands further ahead.
MpcInput<kN> walkingInput() {
  MpcInput<kN> in;
  const Scalar yaw = 0.4;
  in.x0 << 0.03, -0.02, yaw, 0.0, 0.0, 0.86, 0.1, -0.15, 0.2, 0.4, 0.05, 0.02;
  const Matrix3 Rz = rotZ(yaw);
  Vector3 c = in.x0.segment<3>(3);
  const Vector3 vcmd = Rz * Vector3(0.5, 0, 0);
  for (int k = 0; k < kN; ++k) {
    const auto kk = std::size_t(k);
    c += vcmd * 0.04;
    in.x_ref[kk].setZero();
    in.x_ref[kk](2) = yaw;
    in.x_ref[kk].segment<3>(3) << c.x(), c.y(), 0.86;
    in.x_ref[kk].segment<3>(9) = vcmd;
    const bool ds = k < 2, ls = k >= 2 && k < 8;
    in.contact[kk] = {true, ds || !ls};
    in.foot[kk][0] = Rz * Vector3(0.0, 0.1, 0.0);
    in.foot[kk][1] = Rz * Vector3(k < 8 ? -0.1 : 0.25, -0.1, 0.0);
    in.foot[kk][1].z() = 0.0;
    in.foot_yaw[kk] = {yaw, yaw};
  }
  return in;
}

}  // namespace

TEST(CentroidalMpc, StandingEquilibrium) {
  static Mpc mpc;
  mpc.model = testModel();
  const Vector3 c0(0.03, 0.0, 0.85);
  const auto in = standingInput(c0);
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal) << to_string(mpc.qpStatus());
  EXPECT_EQ(mpc.numVariables(), 12 * kN);
  EXPECT_EQ(mpc.numInequalities(), 10 * kN);
  const Scalar mg = mpc.model.mass * 9.81;
  Scalar worst_f = 0, worst_tau = 0, worst_drift = 0;
  for (int k = 0; k < kN; ++k) {
    Vector3 f = Vector3::Zero(), tau = Vector3::Zero();
    for (int s = 0; s < 2; ++s) {
      const Force u = mpc.wrench(k, s);
      f += u.tail<3>();
      tau += u.head<3>() + (in.foot[std::size_t(k)][std::size_t(s)] - c0).cross(Vector3(u.tail<3>()));
      // centre of pressure inside the sole: CoP = p + (-n_y, n_x) / f_z in the sole axes
      ASSERT_GT(u(5), 0.0);
      EXPECT_LE(std::abs(u(0)) / u(5), mpc.settings.half_width + 1e-9);
      EXPECT_LE(std::abs(u(1)) / u(5), mpc.settings.half_length + 1e-9);
    }
    worst_f = std::max(worst_f, (f - Vector3(0, 0, mg)).norm() / mg);
    worst_tau = std::max(worst_tau, tau.norm());
    worst_drift = std::max(worst_drift, (mpc.predictedState(k + 1) - in.x0).norm());
  }
  std::printf("[ measured ] standing: |sum f - mg|/mg %.2e, |torque about CoM| %.2e N m, drift %.2e\n", worst_f,
              worst_tau, worst_drift);
  // The R weight on the wrenches pulls them slightly below m g; measured ~1e-5 relative, 1e-4 N m
  // and 1e-6 state drift; bounds 10x.
  EXPECT_LT(worst_f, 1e-4);
  EXPECT_LT(worst_tau, 1e-3);
  EXPECT_LT(worst_drift, 1e-5);
  // both feet share the load equally (symmetric stance), within 1 %
  EXPECT_NEAR(mpc.wrench(0, 0)(5), mpc.wrench(0, 1)(5), 0.01 * mg);
}

TEST(CentroidalMpc, PredictionMatchesForwardIntegration) {
  static Mpc mpc;
  mpc.model = testModel();
  const auto in = walkingInput();
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal) << to_string(mpc.qpStatus());
  const Scalar dt = mpc.settings.dt;
  // (a) the linear model M1-M3 the MPC uses (yaw-only inertia rotation, levers from the reference
  // CoM, no gyroscopic term), integrated with small explicit steps: checks the exact
  // discretisation M4 and the condensing M5; (b) the nonlinear rigid body (srb_sim.hpp): the
  // linearisation error.
  MpcState xl = in.x0;
  test::SrbState xn;
  xn.R = rotationFromEulerZYX(in.x0.head<3>());
  xn.c = in.x0.segment<3>(3);
  xn.w = in.x0.segment<3>(6);
  xn.v = in.x0.segment<3>(9);
  const int sub = 400;
  const Scalar h = dt / sub;
  Scalar err_lin = 0, err_c = 0, err_R = 0, err_w = 0, err_v = 0;
  for (int k = 0; k < kN; ++k) {
    const auto kk = std::size_t(k);
    const MpcState& xr = k == 0 ? in.x0 : in.x_ref[kk - 1];
    const Matrix3 Rz = rotZ(xr(2));
    const Matrix3 Iinv = Rz * mpc.model.inertia.inverse() * Rz.transpose();
    test::SrbContacts con;
    Vector3 wdot = Vector3::Zero(), vdot = mpc.model.gravity;
    for (int s = 0; s < 2; ++s) {
      const auto ss = std::size_t(s);
      con.active[ss] = in.contact[kk][ss];
      con.p[ss] = in.foot[kk][ss];
      con.u[ss] = mpc.wrench(k, s);
      if (!in.contact[kk][ss]) {
        EXPECT_EQ(mpc.wrench(k, s).norm(), 0.0);  // M8
        continue;
      }
      const Force& u = con.u[ss];
      wdot += Iinv * (u.head<3>() + (con.p[ss] - mpc.leverPoint(k)).cross(Vector3(u.tail<3>())));
      vdot += u.tail<3>() / mpc.model.mass;
    }
    for (int i = 0; i < sub; ++i) {  // midpoint rule: exact for this piecewise-quadratic motion
      const Vector3 w_mid = xl.segment<3>(6) + 0.5 * h * wdot;
      xl.head<3>() += h * Rz.transpose() * w_mid;
      xl.segment<3>(3) += h * (xl.segment<3>(9) + 0.5 * h * vdot);
      xl.segment<3>(6) += h * wdot;
      xl.segment<3>(9) += h * vdot;
      test::srbStep(mpc.model, xn, con, h);
    }
    const MpcState& xp = mpc.predictedState(k + 1);
    err_lin = std::max(err_lin, (xp - xl).norm());
    err_c = std::max(err_c, (xp.segment<3>(3) - xn.c).norm());
    err_R = std::max(err_R, log3(rotationFromEulerZYX(xp.head<3>()).transpose() * xn.R).norm());
    err_w = std::max(err_w, (xp.segment<3>(6) - xn.w).norm());
    err_v = std::max(err_v, (xp.segment<3>(9) - xn.v).norm());
    // the interpolated state at mid-step agrees with the step ends' model
    EXPECT_LT((mpc.stateAt(dt * (k + 1)) - xp).norm(), 1e-9 * (1 + xp.norm()));
  }
  std::printf("[ measured ] linear model: %.2e; nonlinear SRB over %.2f s: |c| %.2e m, |R| %.2e rad, |w| %.2e "
              "rad/s, |v| %.2e m/s\n",
              err_lin, kN * dt, err_c, err_R, err_w, err_v);
  // (a) roundoff only: measured ~1e-14, bound 1e-10.
  EXPECT_LT(err_lin, 1e-10);
  // (b) the translational dynamics are linear (c, v: roundoff, measured 7e-15); the rotation is
  // linearised (roll/pitch ~0.03 rad, |w| ~0.27 rad/s, yaw-only inertia, no w x Iw, mid-step
  // levers of the previous pass): measured R 3.3e-3 rad, w 3.5e-2 rad/s over 0.4 s; bounds ~3x.
  // (With relinearizations = 0 the levers come from the reference: R 0.13 rad, w 0.8 rad/s.)
  EXPECT_LT(err_c, 1e-10);
  EXPECT_LT(err_v, 1e-10);
  EXPECT_LT(err_R, 1e-2);
  EXPECT_LT(err_w, 1e-1);
}

TEST(CentroidalMpc, ConstraintsHoldOnWalkingPlan) {
  static Mpc mpc;
  mpc.model = testModel();
  const auto in = walkingInput();
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal);
  // KKT-independent check of M7 on the returned wrenches, in the sole axes
  Scalar worst = 0;
  for (int k = 0; k < kN; ++k) {
    for (int s = 0; s < 2; ++s) {
      if (!in.contact[std::size_t(k)][std::size_t(s)]) continue;
      const Matrix3 Rt = rotZ(in.foot_yaw[std::size_t(k)][std::size_t(s)]).transpose();
      const Force u = mpc.wrench(k, s);
      const Vector3 n = Rt * u.head<3>(), f = Rt * u.tail<3>();
      const auto& st = mpc.settings;
      const Scalar viol[] = {std::abs(f.x()) - st.friction * f.z(), std::abs(f.y()) - st.friction * f.z(),
                             std::abs(n.x()) - st.half_width * f.z(), std::abs(n.y()) - st.half_length * f.z(),
                             std::abs(n.z()) - st.torsion * f.z(), st.fz_min - f.z(), f.z() - st.fz_max};
      for (Scalar v : viol) worst = std::max(worst, v);
    }
  }
  EXPECT_LT(worst, 1e-6);  // feasibility tolerance of the QP (1e-9 scaled by the row norms)
}

TEST(CentroidalMpc, FallbackOnBadInputAndQpFailure) {
  static Mpc mpc;
  mpc.model = testModel();
  const Scalar mg = mpc.model.mass * 9.81;
  auto in = standingInput(Vector3(0.03, 0.05, 0.85));  // CoM over the left quarter: 75 % left
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal);
  in.x0(4) = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_EQ(mpc.solve(in), MpcStatus::InvalidInput);
  const auto check = [&](Scalar left_share) {
    for (int k = 0; k < kN; ++k) {
      EXPECT_TRUE(mpc.predictedState(k + 1).allFinite());
      EXPECT_NEAR(mpc.wrench(k, 0)(5) + mpc.wrench(k, 1)(5), mg, 1e-9 * mg);
      EXPECT_NEAR(mpc.wrench(k, 0)(5), left_share * mg, 1e-9 * mg);
    }
    const auto ref = mpc.bodyReference(0.013);
    EXPECT_TRUE(ref.R.allFinite() && ref.p.allFinite() && ref.twist.allFinite() && ref.accel.allFinite());
    EXPECT_EQ(ref.accel.norm(), 0.0);
  };
  check(0.75);  // last finite x0 (CoM y = 0.05 between soles at +-0.1)
  in = standingInput(Vector3(0.03, 0.05, 0.85));
  mpc.settings.fz_min = 2000.0;  // above fz_max: the QP reports InvalidBounds
  EXPECT_EQ(mpc.solve(in), MpcStatus::QpFailed);
  EXPECT_EQ(mpc.qpStatus(), qp::QpStatus::InvalidBounds);
  check(0.75);
  mpc.settings.fz_min = 0.0;
  EXPECT_EQ(mpc.solve(in), MpcStatus::Optimal);
}

TEST(CentroidalMpc, FlightHasNoVariables) {
  static Mpc mpc;
  mpc.model = testModel();
  auto in = standingInput(Vector3(0, 0, 0.9));
  for (auto& c : in.contact) c = {false, false};
  in.x0.segment<3>(9) << 1.0, 0.0, 0.5;
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal);
  EXPECT_EQ(mpc.numVariables(), 0);
  // ballistic: c(t) = c0 + v0 t + g t^2 / 2 exactly
  const Scalar t = kN * mpc.settings.dt;
  const Vector3 c = Vector3(0, 0, 0.9) + Vector3(1.0, 0, 0.5) * t + 0.5 * t * t * mpc.model.gravity;
  EXPECT_LT((mpc.predictedState(kN).segment<3>(3) - c).norm(), 1e-12);
}
}  // namespace test_mpc
