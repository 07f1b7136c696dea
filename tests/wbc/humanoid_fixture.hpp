#pragma once
// Shared set-up for the humanoid controller tests (the second reference robot, same controller template).
#include <random>

#include "random_state.hpp"
#include "spwbc/robots/humanoid_wbc.hpp"
#include "wbc_checks.hpp"
// The controllers: compiled once per build in spwbc_reference_controllers (extern templates).
#include "reference_controllers.hpp"

namespace spwbc::test {

struct HumanoidFixture {
  robots::HumanoidModel model = robots::makeHumanoidModel();
  robots::HumanoidLoopModel loops = robots::makeHumanoidLoopModel(model);
  wbc::RobotParameters<robots::HumanoidDescription> params = robots::humanoidParameters();
  robots::HumanoidData data;
  robots::HumanoidLoopData ld;
  Vec<robots::HumanoidTree::NQ> q0;
  bool stance_ok = false;
  std::mt19937 rng{kSeed};

  HumanoidFixture() { stance_ok = robots::humanoidStandingConfiguration(model, loops, data, ld, q0).ok(); }
  robots::HumanoidReferences standing(const Vec<robots::HumanoidTree::NQ>& q) {
    return wbc::holdReferences(model, data, params, q);
  }
  bool randomClosedState(Vec<robots::HumanoidTree::NQ>& q, Vec<robots::HumanoidTree::NV>& v, Scalar amp = 0.15,
                         Scalar vamp = 0.5) {
    return randomClosedStateNear(model, data, loops, ld, q0, rng, q, v, amp, vamp);
  }
};

}  // namespace spwbc::test
