// Instantiates every template of include/spwbc/hardware/ on the reference biped (and the state
// update on the humanoid, whose loops include a rank-deficient revolute closure) so that the strict
// flags (-fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow, g++-12 and
// clang++-14) see real code. Syntax-only, in the one strict translation unit of tests/headers
// (CTests headers_strict_<compiler>).
#include <spwbc/hardware/hardware.hpp>
#include <spwbc/robots/biped_hardware.hpp>
#include <spwbc/robots/humanoid_loops.hpp>

namespace {
using namespace spwbc;
using namespace spwbc::hardware;

struct MinimalRobot {
  static constexpr int kNumActuated = kBipedNumActuated;
  RobotReading read() { return {}; }
  void write(const JointCommand&) {}
  Scalar period() const { return 0.001; }
};
static_assert(RobotInterface<MinimalRobot>);

[[maybe_unused]] int instantiateHardware() {
  static const auto model = robots::makeBipedModel();
  static const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  MinimalRobot robot;
  const RobotReading r = robot.read();
  SafetySupervisor<kBipedNumActuated> sup(safetyConfig(model));
  ReadingMonitor<kBipedNumActuated> mon(readingLimits(model));
  const ReadingCheck chk = sup.onReading(r);
  const ReadingCheck chk2 = mon.check(r);
  Vec<39> q = robots::bipedStandingConfiguration();
  Vec<34> v = Vec<34>::Zero();
  const StateUpdateResult res = updateBipedState(model, data, lm, ld, r, q, v);
  const JointCommand cmd = sup.filter(JointCommand{});
  robot.write(cmd);
  const Vec<kBipedNumActuated> tau = driveTorque(cmd, r.q_act, r.v_act, actuatedLimits(model).effort);
  sup.engage(SafeModeReason::Requested);
  sup.release();
  return int(chk.ok()) + int(chk2.ok()) + int(res.ok()) + int(tau.sum()) + int(isValid(dampingCommand<12>(tau))) +
         int(to_string(res.status)[0]) + int(to_string(chk.status)[0]) + int(to_string(sup.reason())[0]);
}
[[maybe_unused]] int instantiateHumanoid() {
  using T = robots::HumanoidTree;
  static const auto model = robots::makeHumanoidModel();
  static robots::HumanoidData data;
  static robots::HumanoidLoopData ld;
  static const auto lm = robots::makeHumanoidLoopModel(model, data, ld);
  Vec<T::NQ> q;
  Vec<T::NV> v = Vec<T::NV>::Zero();
  const LoopSolverResult st = robots::humanoidStandingConfiguration(model, lm, data, ld, q);
  const RobotReadingFor<T> r;
  const StateUpdateResult res = updateState(model, data, lm, ld, r, q, v);
  const JointCommandFor<T> cmd = SafetySupervisor<T::NV_ACTUATED>(safetyConfig(model)).filter(JointCommandFor<T>{});
  return int(st.ok()) + int(res.ok()) + int(isValid(cmd));
}
}  // namespace

int spwbc_hardware_strict_marker() { return instantiateHardware() + instantiateHumanoid(); }
