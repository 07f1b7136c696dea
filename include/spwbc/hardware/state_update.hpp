#pragma once
/// @file state_update.hpp
/// Reading → full spanning-tree state (q, v) (Sec. II-C, "state estimation" in the loops layer):
///   1. actuated joints (motor side) from the reading;
///   2. floating base from the backend's ground truth (default), or left as the caller set it
///      (base_from_ground_truth = false: the caller's own estimator fills q/v's base segments).
///      No state estimator (e.g. Bloesch et al. 2013) is part of spwbc yet;
///   3. passive loop joints (ankle pitch / roll, the rods' ball joints) by the closed-loop forward
///      position solver (eq. 7), warm-started from the passive values already in q (the previous
///      tick's), then their velocities by the forward velocity solver (eq. 8).
/// q / v are in-out: pass the previous tick's state (the first call: a closed configuration near
/// the robot's, e.g. bipedStandingConfiguration()). robots/biped_hardware.hpp has the
/// reference biped's wrapper updateBipedState. On failure the passive joints keep their
/// previous values (position and velocity), the actuated and base parts are still updated, and
/// the status says what failed. An invalid reading (non-finite) changes nothing.
/// The passive joints that are not in any loop (none on the reference biped) keep their values.
#include <cmath>
#include <cstdint>

#include "spwbc/hardware/robot_interface.hpp"
#include "spwbc/loops/solvers.hpp"

namespace spwbc::hardware {

enum class StateUpdateStatus : std::uint8_t {
  Ok,
  InvalidReading,        ///< non-finite numbers in the reading: q, v unchanged
  NoGroundTruth,         ///< base_from_ground_truth but the reading has none: base unchanged, rest updated
  PositionSolverFailed,  ///< forward position solver failed: passive q and v kept from the previous tick
  VelocitySolverFailed,  ///< forward velocity solver failed: passive v kept from the previous tick
};

constexpr const char* to_string(StateUpdateStatus s) {
  switch (s) {
    case StateUpdateStatus::Ok: return "ok";
    case StateUpdateStatus::InvalidReading: return "invalid-reading";
    case StateUpdateStatus::NoGroundTruth: return "no-ground-truth";
    case StateUpdateStatus::PositionSolverFailed: return "position-solver-failed";
    case StateUpdateStatus::VelocitySolverFailed: return "velocity-solver-failed";
  }
  return "unknown";
}

struct StateUpdateOptions {
  bool base_from_ground_truth = true;
  LoopSolverOptions position{};  ///< forward position solver (warm start: 1-3 Newton steps at 1 kHz)
  LoopSolverOptions velocity{};  ///< forward velocity solver
};

struct StateUpdateResult {
  StateUpdateStatus status = StateUpdateStatus::InvalidReading;
  LoopSolverResult position{};  ///< forward position solve (iterations, ‖φ‖∞)
  LoopSolverResult velocity{};  ///< forward velocity solve
  bool ok() const { return status == StateUpdateStatus::Ok; }
};

/// One state update for any tree with a free-flyer root and loop set LS.
template <class LS>
StateUpdateResult updateState(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                              const LoopModel<LS>& lm, LoopData<LS>& ld,
                              const RobotReadingT<LS::Tree::NV_ACTUATED>& reading, Vec<LS::NQ>& q, Vec<LS::NV>& v,
                              const StateUpdateOptions& opt = {}) {
  using Tree = typename LS::Tree;
  constexpr int NA = Tree::NV_ACTUATED;
  static_assert(Tree::kinds[0] == JointKind::FreeFlyer, "updateState expects a floating-base tree");
  StateUpdateResult res;
  if (!reading.q_act.allFinite() || !reading.v_act.allFinite() || !q.allFinite() || !v.allFinite() ||
      (opt.base_from_ground_truth && reading.has_ground_truth &&
       (!reading.base_pose.allFinite() || !reading.base_twist.allFinite())))
    return res;

  for (int i = 0; i < NA; ++i) {
    q[actuated_q<Tree>[std::size_t(i)]] = reading.q_act[i];
    v[Tree::actuated_v[std::size_t(i)]] = reading.v_act[i];
  }
  res.status = StateUpdateStatus::Ok;
  if (opt.base_from_ground_truth) {
    if (reading.has_ground_truth) {
      q.template head<7>() = reading.base_pose;
      q.template segment<4>(3).normalize();
      v.template head<6>() = reading.base_twist;
    } else {
      res.status = StateUpdateStatus::NoGroundTruth;
    }
  }

  // Forward position: the solver only writes q on success, so a failure keeps the warm start
  // (the previous passive values).
  res.position = solveForwardPosition(model, data, lm, ld, q, opt.position);
  if (!res.position.ok()) {
    res.status = StateUpdateStatus::PositionSolverFailed;
    return res;  // the loops are not closed at q: keep the previous passive velocities too
  }
  res.velocity = solveForwardVelocity(model, data, lm, ld, q, v, opt.velocity);
  if (!res.velocity.ok()) res.status = StateUpdateStatus::VelocitySolverFailed;
  return res;
}

}  // namespace spwbc::hardware
