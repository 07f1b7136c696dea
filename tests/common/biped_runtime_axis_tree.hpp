#pragma once
// The reference biped with every revolute joint a run-time-axis JointRevolute (axis read from
// Model::axis): the same bodies, parents, actuation and mechanism tags as robots::BipedTree, whose
// revolute joints are axis-typed (JointRevoluteX/Y/Z); only the joint types differ.
// makeBipedRuntimeAxisModel() copies every parameter of robots::makeBipedModel(). Used by the
// dynamics tests (the general kernels against the axis-typed ones) and bench_dynamics (what the
// axis types save).
#include "spwbc/robots/biped.hpp"

namespace spwbc::test {

// clang-format off
using BipedRuntimeAxisTree = Tree<
    Link<JointFreeFlyer, -1, Actuation::Unactuated>,                          // 0 pelvis
    Link<JointRevolute, 0, Actuation::Actuated>,                              // 1 l_hip_yaw
    Link<JointRevolute, 1, Actuation::Actuated>,                              // 2 l_hip_roll
    Link<JointRevolute, 2, Actuation::Actuated>,                              // 3 l_hip_pitch
    Link<JointRevolute, 3, Actuation::Actuated>,                              // 4 l_knee
    Link<JointRevolute, 4, Actuation::Passive>,                               // 5 l_ankle_pitch
    Link<JointRevolute, 5, Actuation::Passive>,                               // 6 l_ankle_roll
    Link<JointRevolute, 4, Actuation::Actuated, Mechanism::Parallel>,         // 7 l_motor_a
    Link<JointSpherical, 7, Actuation::Passive, Mechanism::Parallel>,         // 8 l_rod_a
    Link<JointRevolute, 4, Actuation::Actuated, Mechanism::Parallel>,         // 9 l_motor_b
    Link<JointSpherical, 9, Actuation::Passive, Mechanism::Parallel>,         // 10 l_rod_b
    Link<JointRevolute, 0, Actuation::Actuated>,                              // 11 r_hip_yaw
    Link<JointRevolute, 11, Actuation::Actuated>,                             // 12 r_hip_roll
    Link<JointRevolute, 12, Actuation::Actuated>,                             // 13 r_hip_pitch
    Link<JointRevolute, 13, Actuation::Actuated>,                             // 14 r_knee
    Link<JointRevolute, 14, Actuation::Passive>,                              // 15 r_ankle_pitch
    Link<JointRevolute, 15, Actuation::Passive>,                              // 16 r_ankle_roll
    Link<JointRevolute, 14, Actuation::Actuated, Mechanism::Parallel>,        // 17 r_motor_a
    Link<JointSpherical, 17, Actuation::Passive, Mechanism::Parallel>,        // 18 r_rod_a
    Link<JointRevolute, 14, Actuation::Actuated, Mechanism::Parallel>,        // 19 r_motor_b
    Link<JointSpherical, 19, Actuation::Passive, Mechanism::Parallel>>;       // 20 r_rod_b
// clang-format on
static_assert(BipedRuntimeAxisTree::kinds == robots::BipedTree::kinds &&
              BipedRuntimeAxisTree::parents == robots::BipedTree::parents);

/// Model<BipedRuntimeAxisTree> with every parameter of the reference biped.
inline Model<BipedRuntimeAxisTree> makeBipedRuntimeAxisModel() {
  const robots::BipedModel b = robots::makeBipedModel();
  Model<BipedRuntimeAxisTree> m;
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
