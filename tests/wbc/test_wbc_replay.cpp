// Replay (issue: "whoever debugs a failed tick in the field needs exactly this"): a controller
// tick's HQP is written to a plain-text file, read back exactly, and re-solved offline by the
// independent reference implementation of eq. 11 to the same solution. The file is left in the
// build directory for the `hqp_replay_tool` CTest (tools/hqp_replay.cpp).
#include <gtest/gtest.h>

#include "hqp_replay.hpp"
#include "reference_hqp.hpp"
#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_wbc_replay {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;

TEST(Replay, WriteReadAndResolveOneTick) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  Vec<34> v = Vec<34>::Zero();
  v[4] = 0.2;
  auto ref = f.standing(q);
  WbcOutput out;
  ASSERT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::Ok);
  const std::string path = std::string(SPWBC_BINARY_DIR) + "/tests/wbc/replay_rd_ds.txt";
  ASSERT_TRUE(tools::writeReplay(path.c_str(), rd.problem<0>().hqp));
  tools::ReplayProblem p;
  ASSERT_TRUE(tools::readReplay(path.c_str(), p));
  const auto& L0 = rd.problem<0>().hqp.level<0>();
  EXPECT_EQ(p.nv, 62);
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ((p.levels[0].A - L0.A).norm(), 0.0);  // %.17g round-trips exactly
  EXPECT_EQ((p.levels[0].D - L0.D).norm(), 0.0);
  EXPECT_EQ((p.solution - rd.problem<0>().hqp.solution()).norm(), 0.0);
  std::vector<RefLevel> levels;
  for (const auto& l : p.levels) levels.push_back({l.A, l.b, l.D, l.lo, l.hi});
  const auto r = referenceHqp(levels, p.lb, p.ub, rd.problem<0>().hqp.settings.regularization);
  ASSERT_TRUE(r.ok);
  const double d = (r.xi - p.solution).norm() / std::max(1.0, r.xi.norm());
  std::printf("[ replay   ] reference re-solve vs recorded tick: %.3e\n", d);
  EXPECT_LT(d, 1e-6);
}

TEST(Replay, RecordedBoundViolationRegression) {
  // A recorded tick (FD, double support, random state) where the HQP once returned friction-pyramid
  // coefficients 4.3 below their lower bound 0 with status Optimal (roundoff at z = 0 let a
  // dependent bound row look infeasible at level 2; fixed in hqp.hpp by widening the shifted bounds). Re-solved here with the fixed-size
  // HQP of the FD-DS controller, cold and warm.
  tools::ReplayProblem p;
  ASSERT_TRUE(tools::readReplay((std::string(SPWBC_SOURCE_DIR) + "/tests/wbc/data_hqp_bound_violation.txt").c_str(), p));
  using Pb = BipedFdWbc::Problem<int(wbc::ContactPhase::DS)>;
  static Pb::Hqp h;
  ASSERT_EQ(p.nv, Pb::NX);
  auto fill = [&] {
    h.level<0>().A = p.levels[0].A;  h.level<0>().b = p.levels[0].b;
    h.level<0>().D = p.levels[0].D;  h.level<0>().lo = p.levels[0].lo;  h.level<0>().hi = p.levels[0].hi;
    h.level<1>().A = p.levels[1].A;  h.level<1>().b = p.levels[1].b;
    h.level<2>().A = p.levels[2].A;  h.level<2>().b = p.levels[2].b;
    h.lb = p.lb;
    h.ub = p.ub;
  };
  fill();
  for (bool warm : {false, true, true}) {
    ASSERT_EQ(h.solve(warm), qp::QpStatus::Optimal);
    const double viol = std::max((h.lb - h.solution()).maxCoeff(), (h.solution() - h.ub).maxCoeff());
    std::printf("[ replay   ] recorded case, %s: bound violation %.3e\n", warm ? "warm" : "cold", std::max(0.0, viol));
    EXPECT_LE(viol, 1e-8);
  }
}
}  // namespace test_wbc_replay
