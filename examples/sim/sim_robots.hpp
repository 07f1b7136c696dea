#pragma once
/// @file sim_robots.hpp
/// The robots the simulation example can run: for each, its description, task stack, model
/// factories, start pose, MJCF and the per-(robot, formulation) controller factories
/// (sim_controllers.cpp). A robot struct is all the simulation loop (sim_loop.hpp) knows of a robot.
#include <spwbc/robots/biped_stance.hpp>
#include <spwbc/robots/biped_wbc.hpp>
#include <spwbc/robots/humanoid_wbc.hpp>
#include <reference_estimator.hpp>  // the two-foot base estimator: extern template

#include <cstring>
#include <memory>

#include "sim_controllers.hpp"

namespace spwbc::sim {

struct bipedRobot {
  using Description = robots::BipedDescription;
  using Stack = robots::BipedStack;
  using Tree = robots::BipedTree;
  static constexpr const char* name = "biped";
  static constexpr const char* mjcf = SPWBC_BIPED_MJCF;
  static constexpr int pelvis_frame = robots::BipedFrames::pelvis;
  static constexpr int pelvis_body = robots::BipedBodies::pelvis;
  static constexpr int foot_body[2] = {robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  static Model<Tree> model() { return robots::makeBipedModel(); }
  static LoopModel<robots::BipedLoops> loops(const Model<Tree>& m) { return robots::makeBipedLoopModel(m); }
  static wbc::RobotParameters<Description> parameters() { return robots::bipedParameters(); }
  static bool stance(const Model<Tree>& m, const LoopModel<robots::BipedLoops>& l, Vec<Tree::NQ>& q) {
    return robots::bipedCrouchedConfiguration(m, l, q);
  }
};

/// Drive gains per actuated joint (the drives' PD around the WBC's predicted motion): the motors of
/// parallel mechanisms softer than the serial joints.
template <class Tree>
void driveGains(Vec<Tree::NV_ACTUATED>& kp, Vec<Tree::NV_ACTUATED>& kd) {
  for (int i = 0; i < Tree::NV_ACTUATED; ++i) {
    const bool motor = Tree::mechanisms[std::size_t(Tree::bodyOfV(Tree::actuated_v[std::size_t(i)]))] == Mechanism::Parallel;
    kp[i] = motor ? 10.0 : 30.0;
    kd[i] = motor ? 0.3 : 1.0;
  }
}

struct humanoidRobot {
  using Description = robots::HumanoidDescription;
  using Stack = robots::HumanoidStack;
  using Tree = robots::HumanoidTree;
  static constexpr const char* name = "humanoid";
  static constexpr const char* mjcf = SPWBC_HUMANOID_MJCF;
  static constexpr int pelvis_frame = robots::HumanoidFrames::pelvis;
  static constexpr int pelvis_body = robots::HumanoidBodies::pelvis;
  static constexpr int foot_body[2] = {robots::HumanoidBodies::foot[0], robots::HumanoidBodies::foot[1]};
  static Model<Tree> model() { return robots::makeHumanoidModel(); }
  static LoopModel<robots::HumanoidLoops> loops(const Model<Tree>& m) { return robots::makeHumanoidLoopModel(m); }
  static wbc::RobotParameters<Description> parameters() { return robots::humanoidParameters(); }
  static bool stance(const Model<Tree>& m, const LoopModel<robots::HumanoidLoops>& l, Vec<Tree::NQ>& q) {
    static robots::HumanoidData data;  // start-up only
    static robots::HumanoidLoopData ld;
    return robots::humanoidStandingConfiguration(m, l, data, ld, q).ok();
  }
};

}  // namespace spwbc::sim


namespace spwbc::sim {

template <class R>
std::unique_ptr<SimController<typename R::Description>> makeController(
    const char* f, const Model<typename R::Tree>& m, const LoopModel<typename R::Description::Loops>& l,
    const wbc::RobotParameters<typename R::Description>& p) {
  using D = typename R::Description;
  if (std::strcmp(f, "rd") == 0) return makeSimController<D, wbc::Formulation::RD, typename R::Stack>("rd", m, l, p);
  if (std::strcmp(f, "fd") == 0) return makeSimController<D, wbc::Formulation::FD, typename R::Stack>("fd", m, l, p);
  if (std::strcmp(f, "dmc") == 0) return makeSimController<D, wbc::Formulation::DMC, typename R::Stack>("dmc", m, l, p);
  return nullptr;
}
}  // namespace spwbc::sim
