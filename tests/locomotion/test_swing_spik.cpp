// locomotion/swing_spik.hpp on the reference biped: the swing leg's joint references put the sole
// on its reference pose (checked by forward kinematics outside the function), close the ankle
// loops (the loop layer's residual), leave the base and the other leg alone, and allocate nothing.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/locomotion/swing_spik.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_swing_spik {

using namespace spwbc;
using robots::BipedBodies;
using robots::BipedTree;

namespace {
struct SpikSetup {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  robots::BipedData data, check;
  robots::BipedLoopData ld, ld_check;
  SE3 sole;  ///< sole centre in the right foot frame
  Vec<39> q;
  SpikSetup() {
    Vector3 c = Vector3::Zero();
    for (const auto& x : robots::bipedGeometry().foot_vertices) c += 0.25 * x;
    sole = SE3(Matrix3::Identity(), c);
    EXPECT_TRUE(robots::bipedCrouchedConfiguration(model, loops, q));
  }
  SE3 solePose(const Vec<39>& x) {
    forwardKinematics(model, check, x);
    return check.oMi[std::size_t(BipedBodies::foot[1])] * sole;
  }
};
SpikSetup& spikSetup() {
  static SpikSetup s;
  return s;
}
}  // namespace

TEST(SwingSpik, ReachesTheSoleReferenceAndClosesTheLoops) {
  SpikSetup& s = spikSetup();
  const SE3 start = s.solePose(s.q);
  wbc::FrameReference ref;  // a swing sole 8 cm ahead, 5 cm up, 2 cm out, yawed and pitched
  ref.p = start.p + Vector3(0.08, -0.02, 0.05);
  ref.R = (Eigen::AngleAxisd(0.1, Vector3::UnitZ()) * Eigen::AngleAxisd(0.05, Vector3::UnitY())).toRotationMatrix() * start.R;
  Vec<39> q = s.q, qo;
  locomotion::SwingIkResult r;
  for (int call = 0; call < 4; ++call) {  // the controller's use: a few steps per tick from the last state
    r = locomotion::swingLegReferences<robots::BipedLoops, BipedBodies::foot[1]>(s.model, s.data, s.loops, s.ld, q, s.sole, ref, qo);
    ASSERT_TRUE(r.ok);
    q = qo;
  }
  const SE3 T = s.solePose(q);  // independent: forward kinematics of the result
  const Scalar ep = (T.p - ref.p).norm(), er = log3(ref.R * T.R.transpose()).norm();
  std::printf("[ spik     ] sole error after 4 calls: %.2e m, %.2e rad (reported %.2e)\n", ep, er, r.pose_error);
  EXPECT_LT(ep, 1e-13);  // measured 6e-17: Gauss-Newton converges quadratically (12 steps) to roundoff
  EXPECT_LT(er, 1e-13);
  computeLoopResidual(s.model, s.check, s.loops, s.ld_check);  // s.check holds the kinematics of q
  EXPECT_LT(s.ld_check.phi.cwiseAbs().maxCoeff(), 1e-10);  // SPIK closed the ankle loops
  // the base and the left leg are those of the state (its loops re-solved by SPIK to roundoff);
  // the right motors moved with the ankle
  for (int k = 0; k < 7 + 16; ++k) EXPECT_NEAR(q[k], s.q[k], 1e-12) << "q index " << k;
  const int ma = BipedTree::idx_q[std::size_t(BipedBodies::motor_a[1])];
  EXPECT_GT(std::abs(q[ma] - s.q[ma]), 1e-3);
}

TEST(NoMalloc, SwingLegReferences) {
  SpikSetup& s = spikSetup();
  wbc::FrameReference ref;
  const SE3 start = s.solePose(s.q);
  ref.p = start.p + Vector3(0.03, 0, 0.03);
  ref.R = start.R;
  Vec<39> qo;
  long allocations = -1;
  {
    test::NoMallocScope guard;
    const auto r = locomotion::swingLegReferences<robots::BipedLoops, BipedBodies::foot[1]>(s.model, s.data, s.loops, s.ld, s.q, s.sole, ref, qo);
    EXPECT_TRUE(r.ok);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace test_swing_spik
