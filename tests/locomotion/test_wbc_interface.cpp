// locomotion/wbc_interface.hpp on the reference biped's tree: the planner's measurement from a
// state (against finite differences of forward kinematics and against a rigid yaw rotation of the
// whole robot about the world z axis), and the references it writes into wbc::References (mode
// ids = contact phases, the sole frames of the description's contacts).
#include <gtest/gtest.h>

#include "random_state.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/locomotion/wbc_interface.hpp"
#include "spwbc/model/configuration.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_wbc_interface {

using namespace spwbc;
using namespace spwbc::locomotion;
using robots::BipedBodies;
using robots::BipedTree;

namespace {
/// The biped's frames and soles as in robots/biped_wbc.hpp (not included: it pulls in the whole
/// controller), frames listed in a different order so that the frame ids are not the contact ids.
struct SoleDescription {
  using Tree = BipedTree;
  using Loops = robots::BipedLoops;
  using Frames = wbc::FrameList<wbc::Frame<BipedBodies::foot[1]>, wbc::Frame<BipedBodies::pelvis>,
                                wbc::Frame<BipedBodies::foot[0]>>;
  using Contacts = wbc::ContactList<wbc::PolygonContact<2, 4>, wbc::PolygonContact<0, 4>>;  // left, right
  using Modes = wbc::BipedalModes;
};
constexpr int kPelvisFrame = 1;

wbc::RobotParameters<SoleDescription> params() {
  wbc::RobotParameters<SoleDescription> p;
  Vector3 c = Vector3::Zero();
  for (const auto& x : robots::bipedGeometry().foot_vertices) c += 0.25 * x;
  p.frame_placement[0] = p.frame_placement[2] = SE3(Matrix3::Identity(), c);
  return p;
}
}  // namespace

// Base pose and velocity: ω = R v[0:3], ṗ = R v[3:6] against central differences of the base
// placement along q ⊕ (±h v); soles against the foot bodies' placements.
TEST(WbcInterface, MeasurementMatchesFiniteDifferencesOfKinematics) {
  const robots::BipedModel model = robots::makeBipedModel();
  static Data<BipedTree> data;
  const auto p = params();
  std::mt19937 rng(test::kSeed);
  Vec<BipedTree::NQ> q;
  randomConfiguration(model, rng, q);
  const Vec<BipedTree::NV> v = test::randomVector<BipedTree::NV>(rng);
  forwardKinematics(model, data, q);
  LocomotionMeasurement m;
  measureLocomotion<SoleDescription>(data, p, v, m);
  EXPECT_EQ(m.R, data.oMi[0].R);
  EXPECT_EQ(m.p, data.oMi[0].p);

  const Scalar h = 1e-6;
  Vec<BipedTree::NQ> qp, qm;
  integrate(model, q, Vec<BipedTree::NV>(h * v), qp);
  integrate(model, q, Vec<BipedTree::NV>(-h * v), qm);
  forwardKinematics(model, data, qp);
  const SE3 Xp = data.oMi[0];
  forwardKinematics(model, data, qm);
  const SE3 Xm = data.oMi[0];
  const Vector3 pdot_fd = (Xp.p - Xm.p) / (2 * h);
  const Vector3 omega_fd = log3(Xp.R * Xm.R.transpose()) / (2 * h);
  // central differences of O(1) velocities with h = 1e-6: truncation ~1e-12, roundoff ~1e-10
  // (measured: about 1e-10, printed below)
  test::WorstError e_pdot("measureLocomotion pdot vs central difference"), e_omega("measureLocomotion omega vs central difference");
  e_pdot.add((m.pdot - pdot_fd).norm());
  e_omega.add((m.omega - omega_fd).norm());
  EXPECT_LT(e_pdot.value(), 1e-9) << m.pdot.transpose() << " vs " << pdot_fd.transpose();
  EXPECT_LT(e_omega.value(), 1e-9) << m.omega.transpose() << " vs " << omega_fd.transpose();

  forwardKinematics(model, data, q);
  for (int s = 0; s < 2; ++s) {
    const SE3 X = data.oMi[std::size_t(BipedBodies::foot[s])] * p.frame_placement[0];
    EXPECT_LT((m.sole[s] - X.p).norm(), 1e-15);
    EXPECT_NEAR(m.sole_yaw[s], std::atan2(X.R(1, 0), X.R(0, 0)), 1e-15);
  }
}

// At the crouched stance the soles lie flat on the ground (z = 0, yaw 0, mirrored in y); turning
// the whole robot by ψ about the world z axis rotates them by Rz(ψ) and adds ψ to their yaws.
TEST(WbcInterface, SolesFollowARigidYawOfTheRobot) {
  const robots::BipedModel model = robots::makeBipedModel();
  const robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  static Data<BipedTree> data;
  const auto p = params();
  Vec<BipedTree::NQ> q;
  ASSERT_TRUE(robots::bipedCrouchedConfiguration(model, loops, q, 0.3));
  const Vec<BipedTree::NV> v = Vec<BipedTree::NV>::Zero();
  forwardKinematics(model, data, q);
  LocomotionMeasurement m0;
  measureLocomotion<SoleDescription>(data, p, v, m0);
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(m0.sole[s].z(), 0.0, 1e-12) << "the stance puts the soles on the ground";
    EXPECT_NEAR(m0.sole_yaw[s], 0.0, 1e-12);
  }
  EXPECT_NEAR(m0.sole[0].y(), -m0.sole[1].y(), 1e-12);
  EXPECT_GT(m0.sole[0].y(), 0.05) << "contact 0 is the left sole";

  const Scalar psi = 0.7;
  const Matrix3 Rz = Eigen::AngleAxis<Scalar>(psi, Vector3::UnitZ()).toRotationMatrix();
  Vec<BipedTree::NQ> qr = q;
  qr.head<3>() = Rz * q.head<3>();
  const Quaternion qb = Quaternion(Rz) * Quaternion(q[6], q[3], q[4], q[5]);
  qr.segment<4>(3) << qb.x(), qb.y(), qb.z(), qb.w();
  forwardKinematics(model, data, qr);
  LocomotionMeasurement m1;
  measureLocomotion<SoleDescription>(data, p, v, m1);
  for (int s = 0; s < 2; ++s) {
    EXPECT_LT((m1.sole[s] - Rz * m0.sole[s]).norm(), 1e-12);
    EXPECT_NEAR(m1.sole_yaw[s], psi, 1e-12);
  }
}

TEST(WbcInterface, ReferencesGoToTheModeAndTheSoleFrames) {
  PlannerReferences in;
  in.phase = wbc::ContactPhase::RS;
  in.body.p = Vector3(1, 2, 3);
  in.foot[0].p = Vector3(4, 5, 6);  // left: swinging
  in.foot[0].twist << 0, 0, 0, 0.1, 0.2, 0.3;
  in.foot[1].p = Vector3(7, 8, 9);
  in.wrench[1] << 1, 2, 3, 4, 5, 600;
  wbc::References<SoleDescription> out;
  out.com.p = Vector3(-1, -1, -1);  // untouched
  writeReferences<SoleDescription>(in, kPelvisFrame, out);
  EXPECT_EQ(out.mode, 2);  // BipedalModes: ContactMode<false, true> (right sole closed)
  static_assert(!wbc::BipedalModes::At<2>::active[0] && wbc::BipedalModes::At<2>::active[1]);
  EXPECT_EQ(out.frame[1].p, in.body.p);
  EXPECT_EQ(out.frame[2].p, in.foot[0].p);  // contact 0's frame
  EXPECT_EQ(out.frame[2].twist, in.foot[0].twist);
  EXPECT_EQ(out.frame[0].p, in.foot[1].p);  // contact 1's frame
  EXPECT_TRUE(out.wrench[0].isZero(0));
  EXPECT_EQ(out.wrench[1], in.wrench[1]);
  EXPECT_EQ(out.com.p, Vector3(-1, -1, -1));
}

}  // namespace test_wbc_interface
