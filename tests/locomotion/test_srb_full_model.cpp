// The SRB model of the MPC (srb_model.hpp, centroidal_mpc.hpp M2-M3) against spwbc's full
// rigid-body model of the reference biped: inertia (sum of link inertias vs the CRBA's composite
// block), and the CoM / angular acceleration that the same foot wrenches produce (full model with
// the joints locked: H_bb v̇_b = Σ J_bᵀ w - (C + g)_b, CoM acceleration from jacobianCenterOfMass
// plus a finite-difference bias).
#include <gtest/gtest.h>

#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/locomotion/centroidal_mpc.hpp"
#include "spwbc/robots/biped.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_srb_full_model {

using namespace spwbc;
using namespace spwbc::locomotion;
using robots::BipedTree;

namespace {
struct Fixture {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  Vec<BipedTree::NQ> q;
  Fixture() { EXPECT_TRUE(robots::bipedCrouchedConfiguration(model, loops, q, 0.3)); }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}
Vector3 soleCentre() {
  Vector3 c = Vector3::Zero();
  for (const auto& x : robots::bipedGeometry().foot_vertices) c += 0.25 * x;
  return c;
}
}  // namespace

TEST(SrbFullModel, InertiaMatchesCrbaCompositeBlock) {
  auto& fx = fixture();
  static robots::BipedData data;
  const SrbModel srb = srbModelFromTree(fx.model, data, fx.q, 0);
  const Mat<BipedTree::NV, BipedTree::NV> H = crba(fx.model, data, fx.q);
  // base block of the CRBA: [I_o [h]x; [h]xᵀ m] about the pelvis origin in pelvis axes
  const Scalar m = H(3, 3);
  const Vector3 h = unskew(H.block<3, 3>(0, 3));
  const Matrix3 Ic = H.block<3, 3>(0, 0) + skewSquare(h, h) / m;
  EXPECT_NEAR(srb.mass, m, 1e-12 * m);
  EXPECT_NEAR(srb.mass, fx.model.totalMass(), 1e-12 * m);
  EXPECT_LT((srb.com_in_body - h / m).norm(), 1e-12);
  EXPECT_LT((srb.inertia - Ic).norm(), 1e-10 * Ic.norm());
  std::printf("[ measured ] biped SRB: m %.3f kg, CoM in pelvis (%.4f %.4f %.4f) m, I_G diag (%.3f %.3f %.3f)\n",
              srb.mass, srb.com_in_body.x(), srb.com_in_body.y(), srb.com_in_body.z(), srb.inertia(0, 0),
              srb.inertia(1, 1), srb.inertia(2, 2));
}

TEST(SrbFullModel, WrenchesGiveTheSameCentroidalAcceleration) {
  auto& fx = fixture();
  static robots::BipedData data;
  static CentroidalMpc<4> mpc;
  mpc.model = srbModelFromTree(fx.model, data, fx.q, 0);
  forwardKinematics(fx.model, data, fx.q);
  const Vector3 sc = soleCentre();
  Vector3 sole[2];
  for (int s = 0; s < 2; ++s) sole[s] = data.oMi[std::size_t(robots::BipedBodies::foot[s])].actPoint(sc);
  const Vector3 com = centerOfMass(fx.model, data, fx.q);
  // an MPC problem whose solution pushes the CoM forward and pitches the body: its step-0
  // wrenches and predicted accelerations are compared with the full model's
  MpcInput<4> in;
  in.x0 << 0, 0, 0, com, 0, 0, 0, 0, 0, 0;
  for (int k = 0; k < 4; ++k) {
    in.x_ref[std::size_t(k)] = in.x0;
    in.x_ref[std::size_t(k)](3) += 0.02 * (k + 1);
    in.x_ref[std::size_t(k)](1) = 0.05;
    in.contact[std::size_t(k)] = {true, true};
    in.foot[std::size_t(k)] = {sole[0], sole[1]};
    in.foot_yaw[std::size_t(k)] = {0.0, 0.0};
  }
  ASSERT_EQ(mpc.solve(in), MpcStatus::Optimal);
  // full model, joints locked, v = 0
  const Mat<BipedTree::NV, BipedTree::NV> H = crba(fx.model, data, fx.q);
  const Vec<BipedTree::NV> v = Vec<BipedTree::NV>::Zero();
  const Vec<BipedTree::NV> nle = nonLinearEffects(fx.model, data, fx.q, v);
  Vec<BipedTree::NV> tau_ext = Vec<BipedTree::NV>::Zero();
  computeJointJacobians(fx.model, data, fx.q);
  for (int s = 0; s < 2; ++s) {
    Mat<6, BipedTree::NV> J;
    getFrameJacobian(fx.model, data, robots::BipedBodies::foot[s], SE3(Matrix3::Identity(), sc),
                     ReferenceFrame::LocalWorldAligned, J);
    tau_ext += J.transpose() * mpc.wrench(0, s);
  }
  const Vector6 ab = H.topLeftCorner<6, 6>().ldlt().solve(Vector6(tau_ext.head<6>() - nle.head<6>()));
  jacobianCenterOfMass(fx.model, data, fx.q);
  const Vector3 cdd = data.Jcom.leftCols<6>() * ab;  // bias = 0 at v = 0
  const Vector3 wd = data.oMi[0].R * ab.head<3>();   // world angular acceleration of the rigid robot
  // SRB Newton-Euler about the actual CoM (test side) and the MPC's own model (M2-M3, levers
  // about the mid-step CoM of its prediction)
  Vector3 f = Vector3::Zero(), tau = Vector3::Zero();
  for (int s = 0; s < 2; ++s) {
    const Force u = mpc.wrench(0, s);
    f += u.tail<3>();
    tau += u.head<3>() + (sole[s] - com).cross(Vector3(u.tail<3>()));
  }
  const Matrix3 Iw = data.oMi[0].R * mpc.model.inertia * data.oMi[0].R.transpose();
  const Vector3 wd_srb = Iw.inverse() * tau, cdd_srb = f / mpc.model.mass + fx.model.gravity;
  const Vector6& a_mpc = mpc.acceleration(0);
  std::printf("[ measured ] v = 0: full vs SRB |c̈| %.2e m/s², |ω̇| %.2e rad/s²; full vs MPC model |c̈| %.2e, "
              "|ω̇| %.2e (of |ω̇| %.2f)\n",
              (cdd - cdd_srb).norm(), (wd - wd_srb).norm(), (cdd - a_mpc.tail<3>()).norm(),
              (wd - a_mpc.head<3>()).norm(), wd.norm());
  // SRB = Newton-Euler of the locked robot: exact (roundoff, measured ~1e-14)
  EXPECT_LT((cdd - cdd_srb).norm(), 1e-9);
  EXPECT_LT((wd - wd_srb).norm(), 1e-9);
  EXPECT_GT(wd.norm(), 0.1);  // the case is not trivial
  // the MPC's model: translational part exact; the mid-step lever (the CoM moves ~0.7 mm in the
  // first step) costs 0.36 % of ω̇ (measured 4.1e-2 of 11.6 rad/s²); bound 1 %
  EXPECT_LT((cdd - a_mpc.tail<3>()).norm(), 1e-9);
  EXPECT_LT((wd - a_mpc.head<3>()).norm(), 1e-2 * wd.norm());
}

TEST(SrbFullModel, MovingRobotCentroidalMomentumAndBias) {
  auto& fx = fixture();
  static robots::BipedData data;
  const SrbModel srb = srbModelFromTree(fx.model, data, fx.q, 0);
  std::mt19937 rng(test::kSeed);
  test::WorstError e_h("SRB momentum vs X* H_b v (locked joints)"), e_c("c̈ SRB vs full + FD bias");
  const Vector3 sc = soleCentre();
  for (int sample = 0; sample < 20; ++sample) {
    Vec<BipedTree::NV> v = Vec<BipedTree::NV>::Zero();
    v.head<6>() = 0.5 * test::randomVector<6>(rng);  // base twist, joints locked
    const Mat<BipedTree::NV, BipedTree::NV> H = crba(fx.model, data, fx.q);
    const SE3 oMb = data.oMi[0];
    const Vector3 com = centerOfMass(fx.model, data, fx.q);
    // momentum about the CoM, world axes, from the CRBA: h_b = H_b v in pelvis axes
    const Vector6 hb = H.topRows<6>() * v;
    const Vector3 hl = oMb.R * hb.tail<3>();
    const Vector3 ha = oMb.R * hb.head<3>() + (oMb.p - com).cross(hl);
    const Vector3 w = oMb.R * v.head<3>();
    const Vector3 cdot = oMb.R * (v.segment<3>(3) + v.head<3>().cross(srb.com_in_body));
    const Matrix3 Iw = oMb.R * srb.inertia * oMb.R.transpose();
    e_h.add((ha - Iw * w).norm() + (hl - srb.mass * cdot).norm());
    // random foot wrenches, full-model c̈ with the joints locked; bias J̇com v by central FD
    Force u[2];
    Vec<BipedTree::NV> tau_ext = Vec<BipedTree::NV>::Zero();
    computeJointJacobians(fx.model, data, fx.q);
    Vector3 f = Vector3::Zero();
    for (int s = 0; s < 2; ++s) {
      u[s] = 100.0 * test::randomVector<6>(rng);
      u[s](5) += 300.0;
      f += u[s].tail<3>();
      Mat<6, BipedTree::NV> J;
      getFrameJacobian(fx.model, data, robots::BipedBodies::foot[s], SE3(Matrix3::Identity(), sc),
                       ReferenceFrame::LocalWorldAligned, J);
      tau_ext += J.transpose() * u[s];
    }
    const Vec<BipedTree::NV> nle = nonLinearEffects(fx.model, data, fx.q, v);
    const Vector6 ab = H.topLeftCorner<6, 6>().ldlt().solve(Vector6(tau_ext.head<6>() - nle.head<6>()));
    const Scalar eps = 1e-6;
    Vec<BipedTree::NQ> qp, qm;
    integrate(fx.model, fx.q, Vec<BipedTree::NV>(eps * v), qp);
    integrate(fx.model, fx.q, Vec<BipedTree::NV>(-eps * v), qm);
    jacobianCenterOfMass(fx.model, data, qp);
    const Vector3 vp = data.Jcom * v;
    jacobianCenterOfMass(fx.model, data, qm);
    const Vector3 vm = data.Jcom * v;
    jacobianCenterOfMass(fx.model, data, fx.q);
    const Vector3 cdd = data.Jcom.leftCols<6>() * ab + (vp - vm) / (2 * eps);
    e_c.add((cdd - (f / srb.mass + fx.model.gravity)).norm());
  }
  // momentum: roundoff (measured ~1e-14); c̈: Newton's law is exact, the FD bias has error
  // ~eps^2 + 1e-16/eps ~ 1e-10 (measured ~1e-9); bounds 10x.
  EXPECT_LT(e_h.value(), 1e-11);
  EXPECT_LT(e_c.value(), 1e-8);
}
}  // namespace test_srb_full_model
