// No heap in the header-only hardware functions (one control tick's worth): reading checks, the
// supervisor (valid and faulty paths), the drive law and the state update (success and failure).
#include <gtest/gtest.h>

#include <spwbc/hardware/hardware.hpp>
#include <spwbc/robots/biped_hardware.hpp>

#include <limits>

#include "alloc_counter.hpp"

namespace spwbc::hardware {
namespace {

using robots::BipedTree;
constexpr int kNa = kBipedNumActuated;

TEST(HardwareNoMalloc, OneTickOfEveryFunction) {
  const auto model = robots::makeBipedModel();
  const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static SafetySupervisor<kNa> sup(safetyConfig(model));
  const Vec<kNa> effort = actuatedLimits(model).effort;
  Vec<39> q = robots::bipedStandingConfiguration();
  Vec<34> v = Vec<34>::Zero();
  RobotReading r;
  r.has_ground_truth = true;
  r.base_pose = q.head<7>();
  for (int i = 0; i < kNa; ++i) r.q_act[i] = q[actuated_q<BipedTree>[std::size_t(i)]];
  r.q_act[4] = 0.2;  // the forward solver has work to do
  r.v_act.setConstant(0.1);
  JointCommand cmd;
  cmd.kp.setConstant(100);
  cmd.kd.setConstant(5);
  int ok = 0;
  Scalar sum = 0;
  long allocs;
  {
    test::NoMallocScope scope;
    for (int k = 0; k < 20; ++k) {
      r.time = 0.001 * k;
      ok += sup.onReading(r).ok();
      const StateUpdateResult res = updateBipedState(model, data, lm, ld, r, q, v);
      ok += res.ok();
      const JointCommand out = sup.filter(cmd);
      sum += driveTorque(out, r.q_act, r.v_act, effort).sum();
    }
    // Failure paths: NaN reading, stale, invalid command, unreachable motors.
    RobotReading bad = r;
    bad.q_act[0] = std::numeric_limits<Scalar>::quiet_NaN();
    ok += sup.onReading(bad).ok();
    ok += updateBipedState(model, data, lm, ld, bad, q, v).ok();
    for (int k = 0; k < 6; ++k) (void)sup.onReading(r);  // repeated time stamp: stale
    JointCommand nan_cmd = cmd;
    nan_cmd.tau_ff[0] = std::numeric_limits<Scalar>::quiet_NaN();
    sum += driveTorque(sup.filter(nan_cmd), r.q_act, r.v_act, effort).sum();
    RobotReading far = r;
    far.q_act[4] = 1.4;
    far.q_act[5] = -1.4;
    ok += updateBipedState(model, data, lm, ld, far, q, v).ok();
    sup.release();
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(ok, 40);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(sup.engaged());
}

}  // namespace
}  // namespace spwbc::hardware
