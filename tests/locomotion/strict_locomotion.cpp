// Instantiates the locomotion templates under the strict flags of tests/headers (-fno-exceptions
// -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow), in its one strict translation unit.
#include "spwbc/locomotion/planner.hpp"

int spwbc_strict_locomotion_marker() {
  static spwbc::locomotion::LocomotionPlanner<10> planner;
  static spwbc::locomotion::PlannerReferences refs;
  const spwbc::locomotion::LocomotionMeasurement m;
  planner.reset(m);
  const auto st = planner.update(1e-3, spwbc::locomotion::LocomotionCommand{}, m, refs);
  return st.mpc == spwbc::locomotion::MpcStatus::Optimal ? 1 : 0;
}
