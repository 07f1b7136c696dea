// Bad input through every reference controller (biped and humanoid × RD-WBC, FD-WBC, DMC): a table
// of invalid states and references, each ticked from a good state. For every case the status is
// the expected one, the torques sent to the drives are finite and within the motor limits, the
// tick allocates nothing, and the next good tick is Ok again. Plus finite but extreme inputs the
// controller must accept: its clamped output stays within the limits (DMC's unclamped mapping
// does not, which is what the clamp is for).
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "spwbc/hardware/robot_interface.hpp"
#include "humanoid_fixture.hpp"
#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_bad_input {

using namespace spwbc;
using namespace spwbc::test;
using wbc::WbcStatus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One row of the table: a name, what it does to a good (q, v, ref), the status it must give.
template <class Q, class V, class R>
struct Case {
  std::string name;
  std::function<void(Q&, V&, R&)> spoil;
  WbcStatus expected;
};

/// The table, for any description: q / v / ref indices from the description, not typed.
template <class D, class Q, class V, class R>
std::vector<Case<Q, V, R>> table(int passive_q) {
  using C = Case<Q, V, R>;
  constexpr int NMODES = D::Modes::N;
  return {
      C{"nan velocity", [](Q&, V& v, R&) { v[7] = kNaN; }, WbcStatus::NonFiniteInput},
      C{"inf base position", [](Q& q, V&, R&) { q[0] = kInf; }, WbcStatus::NonFiniteInput},
      C{"nan frame reference", [](Q&, V&, R& r) { r.frame[0].p[2] = kNaN; }, WbcStatus::NonFiniteInput},
      C{"inf twist reference", [](Q&, V&, R& r) { r.frame[0].twist[1] = -kInf; }, WbcStatus::NonFiniteInput},
      C{"nan wrench reference", [](Q&, V&, R& r) { r.wrench[0][5] = kNaN; }, WbcStatus::NonFiniteInput},
      C{"nan posture reference", [](Q&, V&, R& r) { r.q[8] = kNaN; }, WbcStatus::NonFiniteInput},
      C{"zero base quaternion", [](Q& q, V&, R&) { q.template segment<4>(3).setZero(); }, WbcStatus::InvalidInput},
      C{"base quaternion of norm 1.1", [](Q& q, V&, R&) { q.template segment<4>(3) *= 1.1; }, WbcStatus::InvalidInput},
      C{"reference rotation scaled by 2", [](Q&, V&, R& r) { r.frame[0].R *= 2.0; }, WbcStatus::InvalidInput},
      C{"reference rotation a reflection",
        [](Q&, V&, R& r) { r.frame[0].R = Vector3(1, 1, -1).asDiagonal(); }, WbcStatus::InvalidInput},
      C{"joint speed 1e6 rad/s", [](Q&, V& v, R&) { v[8] = 1e6; }, WbcStatus::InvalidInput},
      C{"frame reference 1e6 m away", [](Q&, V&, R& r) { r.frame[0].p[0] = 1e6; }, WbcStatus::InvalidInput},
      C{"twist reference 1e6 m/s", [](Q&, V&, R& r) { r.frame[0].twist[4] = 1e6; }, WbcStatus::InvalidInput},
      C{"acceleration feed-forward 1e9", [](Q&, V&, R& r) { r.frame[0].accel[5] = 1e9; }, WbcStatus::InvalidInput},
      C{"wrench reference 1e9 N", [](Q&, V&, R& r) { r.wrench[0][5] = 1e9; }, WbcStatus::InvalidInput},
      C{"posture velocity 1e6", [](Q&, V&, R& r) { r.v[6] = 1e6; }, WbcStatus::InvalidInput},
      C{"mode -1", [](Q&, V&, R& r) { r.mode = -1; }, WbcStatus::InvalidMode},
      C{"mode past the last", [](Q&, V&, R& r) { r.mode = NMODES; }, WbcStatus::InvalidMode},
      // a passive joint of a loop moved by 0.2 rad without closing the loop again
      C{"loops 0.2 rad open", [passive_q](Q& q, V&, R&) { q[passive_q] += 0.2; }, WbcStatus::LoopsOpen},
  };
}

template <class Ctrl, class Q, class V, class R>
void runTable(const char* robot, Ctrl& c, const Model<typename Ctrl::Tree>& model, const Q& q0, const V& v0, const R& r0,
              int passive_q) {
  using D = typename Ctrl::Description;
  typename Ctrl::Output out;
  const Vec<Ctrl::NA> lim = hardware::actuatedLimits(model).effort;  // the motor limits, Tree::actuated_v order
  for (const auto& row : table<D, Q, V, R>(passive_q)) {
    SCOPED_TRACE(std::string(robot) + ": " + row.name);
    Q q = q0;
    V v = v0;
    R r = r0;
    ASSERT_EQ(c.tick(q, v, r, out), WbcStatus::Ok);  // a good tick first: the fallback holds its torques
    row.spoil(q, v, r);
    long allocations = -1;
    WbcStatus st;
    {
      NoMallocScope guard;
      st = c.tick(q, v, r, out);
      allocations = guard.allocations();
    }
    EXPECT_EQ(st, row.expected) << "got " << wbc::to_string(st);
    EXPECT_EQ(out.status, row.expected);
    EXPECT_TRUE(out.fallback);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_LE((out.tau.cwiseAbs() - lim).maxCoeff(), 0.0);
    EXPECT_EQ(allocations, 0);
    q = q0;
    v = v0;
    r = r0;
    EXPECT_EQ(c.tick(q, v, r, out), WbcStatus::Ok) << "no recovery after the bad tick";
    EXPECT_FALSE(out.fallback);
  }
}

/// Finite, accepted but extreme inputs: fast joints (half the absurd bound), a reference 0.5 m
/// off. Whatever the QP does, what leaves for the drives is finite and clamped.
template <class Ctrl, class Q, class V, class R>
void runExtreme(Ctrl& c, const Model<typename Ctrl::Tree>& model, const Q& q0, const V& v0, const R& r0, bool& exceeded) {
  typename Ctrl::Output out;
  Q q = q0;
  V v = v0;
  R r = r0;
  for (int i = 6; i < v.size(); ++i) v[i] = 0.5 * c.settings.velocity_limit_factor * model.velocityLimit[i] * (i % 2 ? 1 : -1);
  r.frame[0].p[0] += 0.5;
  for (int mode = 0; mode < Ctrl::Description::Modes::N; ++mode) {
    r.mode = mode;
    const WbcStatus st = c.tick(q, v, r, out);
    EXPECT_TRUE(st == WbcStatus::Ok || st == WbcStatus::Degraded || st == WbcStatus::QpFailed) << wbc::to_string(st);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_LE((out.tau.cwiseAbs() - hardware::actuatedLimits(model).effort).maxCoeff(), 0.0);
    exceeded = exceeded || out.limit_exceeded;
  }
}

/// The biped at its bent-knee stance with standing references and its three controllers (static
/// storage: a controller is hundreds of kB).
struct Biped {
  WbcFixture f;
  Vec<39> q;
  const Vec<34> v = Vec<34>::Zero();
  robots::BipedReferences ref;
  bool ok = robots::bipedCrouchedConfiguration(f.model, f.loops, q);
  robots::BipedRdWbc rd{f.model, f.loops, f.params};
  robots::BipedFdWbc fd{f.model, f.loops, f.params};
  robots::BipedDmc dmc{f.model, f.loops, f.params};
  Biped() { ref = f.standing(q); }
};
Biped& biped() {
  static Biped b;
  return b;
}

TEST(BadInput, BipedTable) {
  Biped& b = biped();
  ASSERT_TRUE(b.ok);
  const int passive_q = robots::BipedTree::idx_q[std::size_t(robots::BipedBodies::ankle_pitch[0])];
  runTable("biped RD", b.rd, b.f.model, b.q, b.v, b.ref, passive_q);
  runTable("biped FD", b.fd, b.f.model, b.q, b.v, b.ref, passive_q);
  runTable("biped DMC", b.dmc, b.f.model, b.q, b.v, b.ref, passive_q);
}

TEST(BadInput, HumanoidTable) {
  static HumanoidFixture f;
  ASSERT_TRUE(f.stance_ok);
  const Vec<robots::HumanoidTree::NV> v = Vec<robots::HumanoidTree::NV>::Zero();
  const auto ref = f.standing(f.q0);
  const int passive_q = robots::HumanoidTree::idx_q[std::size_t(robots::HumanoidBodies::knee_coupler[0])];
  static robots::HumanoidRdWbc rd(f.model, f.loops, f.params);
  static robots::HumanoidFdWbc fd(f.model, f.loops, f.params);
  static robots::HumanoidDmc dmc(f.model, f.loops, f.params);
  runTable("humanoid RD", rd, f.model, f.q0, v, ref, passive_q);
  runTable("humanoid FD", fd, f.model, f.q0, v, ref, passive_q);
  runTable("humanoid DMC", dmc, f.model, f.q0, v, ref, passive_q);
}

TEST(BadInput, ExtremeButFiniteInputsLeaveClamped) {
  Biped& b = biped();
  ASSERT_TRUE(b.ok);
  bool exceeded[3] = {false, false, false};
  runExtreme(b.rd, b.f.model, b.q, b.v, b.ref, exceeded[0]);
  runExtreme(b.fd, b.f.model, b.q, b.v, b.ref, exceeded[1]);
  runExtreme(b.dmc, b.f.model, b.q, b.v, b.ref, exceeded[2]);
  // the clamp is exercised: at these speeds DMC's mapped torques exceed the motor limits
  EXPECT_TRUE(exceeded[2]);
}

}  // namespace test_bad_input
