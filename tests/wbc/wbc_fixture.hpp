#pragma once
// Shared set-up for the controller tests: the biped, its loops, closed random states near
// standing and standing references.
#include <random>

#include "random_state.hpp"
#include "wbc_checks.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "spwbc/robots/biped_wbc.hpp"
// The controllers: compiled once per build in spwbc_reference_controllers (extern templates).
#include "reference_controllers.hpp"

namespace spwbc::test {

struct WbcFixture {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedLoopModel loops = robots::makeBipedLoopModel(model);
  wbc::RobotParameters<robots::BipedDescription> params = robots::bipedParameters();
  robots::BipedData data;
  robots::BipedLoopData ld;
  std::mt19937 rng{kSeed};

  /// Standing references at q: pelvis at q's pose, soles where they are, half the weight on each foot.
  robots::BipedReferences standing(const Vec<39>& q) { return wbc::holdReferences(model, data, params, q); }

  /// World pose of the sole-centre frame of side s at q (forwardKinematics).
  SE3 sole(const Vec<39>& q, int s) {
    forwardKinematics(model, data, q);
    return data.oMi[std::size_t(robots::BipedBodies::foot[s])] *
           params.frame_placement[std::size_t(robots::BipedFrames::sole[s])];
  }

  /// A closed random state near the bent-knee stance: actuated joints perturbed, loops closed by
  /// the forward solvers (passive from actuated), velocities consistent with the loops.
  bool randomClosedState(Vec<39>& q, Vec<34>& v, Scalar amp = 0.15, Scalar vamp = 0.5) {
    Vec<39> q0;
    if (!robots::bipedCrouchedConfiguration(model, loops, q0)) return false;
    return randomClosedStateNear(model, data, loops, ld, q0, rng, q, v, amp, vamp);
  }
};

}  // namespace spwbc::test
