#pragma once
// Shared set-up for the controller tests: the biped, its loops, closed random states near
// standing and standing references.
#include <random>

#include "random_state.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "spwbc/robots/biped_wbc.hpp"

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

  /// A closed random state near the bent-knee stance: serial joints perturbed, loops closed by the forward
  /// solvers (passive from actuated), velocities consistent with the loops.
  bool randomClosedState(Vec<39>& q, Vec<34>& v, Scalar amp = 0.15, Scalar vamp = 0.5) {
    if (!robots::bipedCrouchedConfiguration(model, loops, q)) return false;
    std::uniform_real_distribution<Scalar> u(-1, 1);
    for (int k : robots::BipedTree::actuated_v) {
      const int b = robots::BipedTree::bodyOfV(k);
      const int iq = robots::BipedTree::idx_q[std::size_t(b)];
      q[iq] += amp * u(rng);
      q[iq] = std::clamp(q[iq], model.lowerPositionLimit[iq] + 0.05, model.upperPositionLimit[iq] - 0.05);
    }
    if (!solveForwardPosition(model, data, loops, ld, q).ok()) return false;
    v.setZero();
    for (int k = 0; k < 6; ++k) v[k] = vamp * u(rng);
    for (int k : robots::BipedTree::actuated_v) v[k] = vamp * u(rng);
    return solveForwardVelocity(model, data, loops, ld, q, v).ok();
  }
};

}  // namespace spwbc::test
