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
  robots::BipedData data;
  robots::BipedLoopData ld;
  std::mt19937 rng{kSeed};

  /// Standing references: pelvis at q's pelvis pose, half the weight on each foot.
  robots::WbcReferences standing(const Vec<39>& q) const {
    robots::WbcReferences r;
    r.phase = wbc::ContactPhase::DS;
    r.body.p = q.head<3>();
    r.body.R = Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix();
    for (int s = 0; s < 2; ++s) r.wrench[s] << 0, 0, 0, 0, 0, 0.5 * model.totalMass() * 9.81;
    return r;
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
