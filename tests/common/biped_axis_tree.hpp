#pragma once
// The reference biped with its revolute joints typed by axis (JointRevoluteX/Y/Z): the same
// bodies, parents, actuation and mechanism tags as robots::BipedTree, only the joint types differ.
// makeBipedAxisModel() copies every parameter of robots::makeBipedModel(). Used by the dynamics
// tests and bench_dynamics to measure what the axis types change; a robot switches by writing
// these joint types in its own Tree.
#include "spwbc/robots/biped.hpp"

namespace spwbc::test {

// clang-format off
using BipedAxisTree = Tree<
    Link<JointFreeFlyer, -1, Actuation::Unactuated>,                          // 0 pelvis
    Link<JointRevoluteZ, 0, Actuation::Actuated>,                             // 1 l_hip_yaw
    Link<JointRevoluteX, 1, Actuation::Actuated>,                             // 2 l_hip_roll
    Link<JointRevoluteY, 2, Actuation::Actuated>,                             // 3 l_hip_pitch
    Link<JointRevoluteY, 3, Actuation::Actuated>,                             // 4 l_knee
    Link<JointRevoluteY, 4, Actuation::Passive>,                              // 5 l_ankle_pitch
    Link<JointRevoluteX, 5, Actuation::Passive>,                              // 6 l_ankle_roll
    Link<JointRevoluteY, 4, Actuation::Actuated, Mechanism::Parallel>,        // 7 l_motor_a
    Link<JointSpherical, 7, Actuation::Passive, Mechanism::Parallel>,         // 8 l_rod_a
    Link<JointRevoluteY, 4, Actuation::Actuated, Mechanism::Parallel>,        // 9 l_motor_b
    Link<JointSpherical, 9, Actuation::Passive, Mechanism::Parallel>,         // 10 l_rod_b
    Link<JointRevoluteZ, 0, Actuation::Actuated>,                             // 11 r_hip_yaw
    Link<JointRevoluteX, 11, Actuation::Actuated>,                            // 12 r_hip_roll
    Link<JointRevoluteY, 12, Actuation::Actuated>,                            // 13 r_hip_pitch
    Link<JointRevoluteY, 13, Actuation::Actuated>,                            // 14 r_knee
    Link<JointRevoluteY, 14, Actuation::Passive>,                             // 15 r_ankle_pitch
    Link<JointRevoluteX, 15, Actuation::Passive>,                             // 16 r_ankle_roll
    Link<JointRevoluteY, 14, Actuation::Actuated, Mechanism::Parallel>,       // 17 r_motor_a
    Link<JointSpherical, 17, Actuation::Passive, Mechanism::Parallel>,        // 18 r_rod_a
    Link<JointRevoluteY, 14, Actuation::Actuated, Mechanism::Parallel>,       // 19 r_motor_b
    Link<JointSpherical, 19, Actuation::Passive, Mechanism::Parallel>>;       // 20 r_rod_b
// clang-format on
static_assert(BipedAxisTree::kinds == robots::BipedTree::kinds && BipedAxisTree::parents == robots::BipedTree::parents);

/// Model<BipedAxisTree> with every parameter of the reference biped.
inline Model<BipedAxisTree> makeBipedAxisModel() {
  const robots::BipedModel b = robots::makeBipedModel();
  Model<BipedAxisTree> m;
  m.jointPlacement = b.jointPlacement;
  m.axis = b.axis;
  m.inertia = b.inertia;
  m.names = b.names;
  m.lowerPositionLimit = b.lowerPositionLimit;
  m.upperPositionLimit = b.upperPositionLimit;
  m.velocityLimit = b.velocityLimit;
  m.effortLimit = b.effortLimit;
  m.gravity = b.gravity;
  return m;
}

}  // namespace spwbc::test
