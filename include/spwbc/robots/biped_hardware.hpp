#pragma once
/// @file biped_hardware.hpp
/// The hardware layer's types for the reference biped (robots/biped.hpp): the reading and command
/// of its 12 actuated joints and its state update. They live in spwbc::hardware (the names the
/// hardware code has always used); the hardware headers themselves take the robot as a template
/// parameter and include nothing from robots/.
#include "spwbc/hardware/robot_interface.hpp"
#include "spwbc/hardware/state_update.hpp"
#include "spwbc/robots/biped_loops.hpp"

namespace spwbc::hardware {

/// The reference biped's reading and command (12 actuated joints).
inline constexpr int kBipedNumActuated = robots::BipedTree::NV_ACTUATED;
using RobotReading = RobotReadingFor<robots::BipedTree>;
using JointCommand = JointCommandFor<robots::BipedTree>;

/// The reference biped's state update: updateState on its loop set (robots/biped_loops.hpp).
inline StateUpdateResult updateBipedState(const robots::BipedModel& model, robots::BipedData& data,
                                          const robots::BipedLoopModel& lm, robots::BipedLoopData& ld,
                                          const RobotReading& reading, Vec<robots::BipedTree::NQ>& q,
                                          Vec<robots::BipedTree::NV>& v, const StateUpdateOptions& opt = {}) {
  return updateState<robots::BipedLoops>(model, data, lm, ld, reading, q, v, opt);
}

}  // namespace spwbc::hardware
