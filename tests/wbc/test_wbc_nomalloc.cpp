// No heap over whole controller ticks (dynamics + loops + tasks + HQP + torques), all three
// controllers, all phases, and over the estimator + controller tick of the simulation loop.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "spwbc/estimation/estimation.hpp"
#include "spwbc/hardware/state_update.hpp"
#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_wbc_nomalloc {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;

TEST(NoMalloc, ControllerTicks) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  static BipedFdWbc fd(f.model, f.loops, f.params);
  static BipedDmc dmc(f.model, f.loops, f.params);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  Vec<34> v = Vec<34>::Zero();
  v[3] = 0.3;
  auto ref = f.standing(q);
  WbcOutput out;
  long n = -1;
  int ok = 0;
  {
    NoMallocScope guard;
    for (wbc::ContactPhase ph : {wbc::ContactPhase::DS, wbc::ContactPhase::LS, wbc::ContactPhase::RS, wbc::ContactPhase::NS}) {
      ref.mode = int(ph);
      ok += rd.tick(q, v, ref, out) == wbc::WbcStatus::Ok;
      ok += fd.tick(q, v, ref, out) == wbc::WbcStatus::Ok;
      ok += dmc.tick(q, v, ref, out) == wbc::WbcStatus::Ok;
    }
    n = guard.allocations();
  }
  std::printf("[ nomalloc ] 12 controller ticks: %ld operator new calls, %d ok\n", n, ok);
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ok, 12);
}

TEST(NoMalloc, EstimatorStateUpdateAndControllerTick) {
  // The whole tick of the simulation loop on the estimate: reading -> state update through the
  // loops (base not from ground truth) -> EKF predict -> stance-foot kinematics -> EKF updates ->
  // base written into (q, v) -> RD-WBC tick.
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  static estimation::BloeschEkf<2> ekf;
  static estimation::FootKinematicsData<BipedLoops> kd;
  estimation::ContactDetector<2> contacts;
  contacts.reset(true);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  Vec<34> v = Vec<34>::Zero();
  ASSERT_EQ(ekf.initialize(q.head<3>(), Matrix3::Identity()), estimation::EstimatorStatus::Ok);
  hardware::RobotReadingT<12> r;
  for (int i = 0; i < 12; ++i) r.q_act[i] = q[hardware::actuated_q<BipedTree>[std::size_t(i)]];
  r.imu.acc = Vector3(0, 0, 9.81);
  hardware::StateUpdateOptions su;
  su.base_from_ground_truth = false;
  const std::array<int, 2> feet{BipedBodies::foot[0], BipedBodies::foot[1]};
  const std::array<Vector3, 2> soles{f.params.frame_placement[1].p, f.params.frame_placement[2].p};
  const Vec<12> sigma = Vec<12>::Constant(1e-4);
  std::array<Vector3, 2> s;
  std::array<Mat<3, 12>, 2> J;
  auto ref = f.standing(q);
  WbcOutput out;
  int ok = 0;
  long n = -1;
  {
    NoMallocScope guard;
    for (int k = 0; k < 20; ++k) {
      r.time = 1e-3 * k;
      const bool su_ok = hardware::updateState<BipedLoops>(f.model, f.data, f.loops, f.ld, r, q, v, su).ok();
      ekf.predict(r.imu, 1e-3);
      const bool fk_ok = estimation::footKinematics(f.model, f.data, f.loops, f.ld, q, feet, soles, kd, s, J) ==
                         estimation::EstimatorStatus::Ok;
      const auto& c = contacts.update({out.wrench[0][5], out.wrench[1][5]});
      for (int i = 0; i < 2; ++i) ekf.update(i, c[std::size_t(i)], s[std::size_t(i)], J[std::size_t(i)], sigma);
      ekf.writeBase(q, v);
      ok += su_ok && fk_ok && rd.tick(q, v, ref, out) == wbc::WbcStatus::Ok;
    }
    n = guard.allocations();
  }
  std::printf("[ nomalloc ] 20 estimator + controller ticks: %ld operator new calls, %d ok\n", n, ok);
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ok, 20);
}
}  // namespace test_wbc_nomalloc
