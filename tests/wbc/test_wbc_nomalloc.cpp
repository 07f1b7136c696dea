// No heap over whole controller ticks (dynamics + loops + tasks + HQP + torques), all three
// controllers, all phases.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "wbc_fixture.hpp"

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
