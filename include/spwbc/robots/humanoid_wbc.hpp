#pragma once
/// @file humanoid_wbc.hpp
/// The humanoid (robots/humanoid.hpp: parallelogram knees, 2RSS-1U ankles, 4-DoF arms) as a
/// whole-body-control description, and its FD-WBC, RD-WBC and DMC from the one template wbc::Wbc.
/// It follows docs/wbc.md's "add your own robot" steps: frames (pelvis, soles, hands), two 4-vertex
/// sole contacts, the biped modes, and Table I's stack with an arm posture task at level 1 (beside the body task).
#include "spwbc/robots/humanoid_loops.hpp"
#include "spwbc/wbc/contact_phase.hpp"
#include "spwbc/wbc/controller.hpp"
#include "spwbc/wbc/hold_references.hpp"

namespace spwbc::robots {

struct HumanoidDescription {
  using B = HumanoidBodies;
  using Tree = HumanoidTree;
  using Loops = HumanoidLoops;
  using Frames = wbc::FrameList<wbc::Frame<B::pelvis>, wbc::Frame<B::foot[0]>, wbc::Frame<B::foot[1]>,
                                wbc::Frame<B::hand[0]>, wbc::Frame<B::hand[1]>>;
  using Contacts = wbc::ContactList<wbc::PolygonContact<1, 4>, wbc::PolygonContact<2, 4>>;
  using Modes = wbc::BipedalModes;
};

/// Frame ids of the humanoid.
struct HumanoidFrames {
  static constexpr int pelvis = 0;
  static constexpr int sole[2] = {1, 2};  ///< left, right sole centre (contact frames)
  static constexpr int hand[2] = {3, 4};
};

inline wbc::RobotParameters<HumanoidDescription> humanoidParameters() {
  const HumanoidGeometry g = humanoidGeometry();
  wbc::RobotParameters<HumanoidDescription> p;
  Vector3 centre = Vector3::Zero();
  for (const auto& x : g.foot_vertices) centre += 0.25 * x;
  p.frame_name = {"pelvis", "l_sole", "r_sole", "l_hand", "r_hand"};
  for (int s = 0; s < 2; ++s) {
    p.frame_placement[std::size_t(HumanoidFrames::sole[s])] = SE3(Matrix3::Identity(), centre);
    p.frame_placement[std::size_t(HumanoidFrames::hand[s])] = SE3(Matrix3::Identity(), g.hand[s]);
    for (int i = 0; i < 4; ++i) p.vertices[std::size_t(s)][std::size_t(i)] = g.foot_vertices[i] - centre;
    p.friction[std::size_t(s)] = g.friction;
  }
  return p;
}

/// The arms hold their posture (References::q), at level 1 beside the body task: at level 2 the
/// body task (level 1) was free to swing the arms to correct the pelvis after an impact, and did,
/// until a shoulder passed 1.5 × its velocity limit (safe mode, fall at the first Fig. 9 drop).
using HumanoidArmPosture =
    wbc::JointPosture<HumanoidBodies::shoulder_pitch[0], HumanoidBodies::shoulder_roll[0], HumanoidBodies::shoulder_yaw[0],
                      HumanoidBodies::elbow[0], HumanoidBodies::shoulder_pitch[1], HumanoidBodies::shoulder_roll[1],
                      HumanoidBodies::shoulder_yaw[1], HumanoidBodies::elbow[1]>;
/// Table I with the arm posture at level 1.
using HumanoidStack =
    wbc::TaskStack<wbc::TaskLevel<wbc::FloatingBaseDynamics, wbc::ContactNoSlip, wbc::LoopAcceleration,
                                  wbc::ActuatorTorqueLimits, wbc::FrictionPyramid>,
                   wbc::TaskLevel<wbc::PassiveZeroTorque, wbc::FrameTask<HumanoidFrames::pelvis>, HumanoidArmPosture>,
                   wbc::TaskLevel<wbc::OpenContactTracking, wbc::ContactWrenchTracking, wbc::LoopForceMinimisation>>;
template <wbc::Formulation F>
using HumanoidWbc = wbc::Wbc<HumanoidDescription, F, HumanoidStack>;
using HumanoidFdWbc = HumanoidWbc<wbc::Formulation::FD>;
using HumanoidRdWbc = HumanoidWbc<wbc::Formulation::RD>;
using HumanoidDmc = HumanoidWbc<wbc::Formulation::DMC>;
using HumanoidReferences = wbc::References<HumanoidDescription>;
using HumanoidWbcOutput = wbc::WbcOutput<HumanoidDescription>;

}  // namespace spwbc::robots
