// Instantiates the locomotion templates under the strict flags of tests/headers (-fno-exceptions
// -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow), in its one strict translation unit.
#include "spwbc/locomotion/planner.hpp"
#include "spwbc/locomotion/swing_spik.hpp"
#include "spwbc/robots/biped_loops.hpp"

int spwbc_strict_locomotion_marker() {
  static spwbc::locomotion::LocomotionPlanner<10> planner;
  static spwbc::locomotion::PlannerReferences refs;
  const spwbc::locomotion::LocomotionMeasurement m;
  planner.reset(m);
  const auto st = planner.update(1e-3, spwbc::locomotion::LocomotionCommand{}, m, refs);
  // the external MPC's hand-over
  static spwbc::locomotion::CentroidalMpc<10> worker;
  static spwbc::locomotion::MpcInput<10> request;
  long stamp = 0;
  if (planner.takeMpcRequest(request, stamp)) {
    worker.solve(request);
    planner.publishMpcSolution(worker.trajectory(), stamp);
  }
  return st.mpc == spwbc::locomotion::MpcStatus::Optimal ? 1 : 0;
}

int spwbc_strict_swing_spik_marker() {
  static const spwbc::robots::BipedModel model = spwbc::robots::makeBipedModel();
  static const spwbc::robots::BipedLoopModel loops = spwbc::robots::makeBipedLoopModel(model);
  static spwbc::robots::BipedData data;
  static spwbc::robots::BipedLoopData ld;
  const spwbc::Vec<spwbc::robots::BipedTree::NQ> q = spwbc::neutral(model);
  spwbc::Vec<spwbc::robots::BipedTree::NQ> qo;
  const auto r = spwbc::locomotion::swingLegReferences<spwbc::robots::BipedLoops, spwbc::robots::BipedBodies::foot[1]>(
      model, data, loops, ld, q, spwbc::SE3(), spwbc::wbc::FrameReference{}, qo);
  return r.ok ? 1 : 0;
}
