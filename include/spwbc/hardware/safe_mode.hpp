#pragma once
/// @file safe_mode.hpp
/// Safe mode: joint damping. The command kp = 0, kd = damping, τ_ff = 0, q_des = v_des = 0, so each
/// drive applies τ = −kd · v (drive.hpp): the robot sinks slowly instead of flailing; no position
/// target, no feed-forward, every number finite whatever the inputs.
///
/// SafetySupervisor<N> sits between the backend and the controller, once per tick:
///
///   const ReadingCheck c = supervisor.onReading(robot.read());   // engages on a bad reading
///   ... state update, controller (skip them while supervisor.engaged()) ...
///   robot.write(supervisor.filter(cmd));                         // damping while engaged
///
/// It engages (latched) on
///   - a rejected reading (reading_check.hpp: non-finite, out of range, stale, time backwards);
///   - an invalid command handed to filter() (non-finite number or a negative gain);
///   - engage(reason) by the caller (e.g. a failed state update or QP, an operator stop).
/// While engaged, filter() returns the damping command regardless of its input. It leaves safe
/// mode only by release(), which succeeds once `release_ticks` readings in a row since the
/// engagement were valid; the caller should re-initialise its controller (references, warm
/// starts) before.
#include <cmath>
#include <cstdint>

#include "spwbc/hardware/reading_check.hpp"

namespace spwbc::hardware {

enum class SafeModeReason : std::uint8_t {
  None,             ///< not engaged
  InvalidReading,   ///< onReading() rejected a reading (see lastReadingFault())
  InvalidCommand,   ///< filter() got a non-finite number or a negative gain
  StateUpdate,      ///< engaged by the caller: the state update failed
  Controller,       ///< engaged by the caller: the controller (QP) failed
  Requested,        ///< engaged by the caller: operator / user request
};

constexpr const char* to_string(SafeModeReason r) {
  switch (r) {
    case SafeModeReason::None: return "none";
    case SafeModeReason::InvalidReading: return "invalid-reading";
    case SafeModeReason::InvalidCommand: return "invalid-command";
    case SafeModeReason::StateUpdate: return "state-update";
    case SafeModeReason::Controller: return "controller";
    case SafeModeReason::Requested: return "requested";
  }
  return "unknown";
}

/// The damping command. Non-finite or negative damping entries are replaced by 0 (no torque), so
/// the result is always finite and passive.
template <int N>
inline JointCommandT<N> dampingCommand(const Vec<N>& damping) {
  JointCommandT<N> c;  // all zero
  for (int i = 0; i < N; ++i) c.kd[i] = std::isfinite(damping[i]) && damping[i] > 0 ? damping[i] : Scalar(0);
  return c;
}

template <int N>
struct SafetyConfig {
  ReadingLimits<N> limits{};
  Vec<N> damping = Vec<N>::Constant(2.0);  ///< kd of the damping command [N·m·s/rad]
  int release_ticks = 100;                 ///< valid readings in a row needed by release()
};

/// Default configuration of a Model's actuated joints: its limits, uniform damping.
template <class Tree>
inline SafetyConfig<Tree::NV_ACTUATED> safetyConfig(const Model<Tree>& model, Scalar damping = 2.0) {
  SafetyConfig<Tree::NV_ACTUATED> c;
  c.limits = readingLimits(model);
  c.damping.setConstant(damping);
  return c;
}

template <int N>
class SafetySupervisor {
 public:
  SafetySupervisor() : SafetySupervisor(SafetyConfig<N>{}) {}
  explicit SafetySupervisor(const SafetyConfig<N>& config)
      : config_(config), monitor_(config.limits), damping_(hardware::dampingCommand<N>(config.damping)) {}

  /// Checks one reading (call once per tick, before using it). Engages on a rejected reading.
  ReadingCheck onReading(const RobotReadingT<N>& r) {
    const ReadingCheck c = monitor_.check(r);
    if (c.ok()) {
      ++valid_ticks_;
    } else {
      valid_ticks_ = 0;
      last_fault_ = c;
      engage(SafeModeReason::InvalidReading);
    }
    return c;
  }

  /// The command to send: `cmd` if not engaged and valid, else the damping command (engaging on an
  /// invalid `cmd`). Returned by value (a few hundred bytes): no reference to a temporary argument.
  JointCommandT<N> filter(const JointCommandT<N>& cmd) {
    if (!engaged_ && !isValid(cmd)) engage(SafeModeReason::InvalidCommand);
    return engaged_ ? damping_ : cmd;
  }

  /// Enters safe mode (the first reason is kept until release()). The count of valid readings
  /// restarts, so release() always needs release_ticks valid readings after the engagement.
  void engage(SafeModeReason reason) {
    if (!engaged_) {
      engaged_ = true;
      valid_ticks_ = 0;
      reason_ = reason == SafeModeReason::None ? SafeModeReason::Requested : reason;
      ++engagements_;
    }
  }
  /// Leaves safe mode if the last release_ticks readings were valid; returns !engaged().
  bool release() {
    if (engaged_ && valid_ticks_ >= config_.release_ticks) {
      engaged_ = false;
      reason_ = SafeModeReason::None;
    }
    return !engaged_;
  }
  /// Back to the initial state (not engaged, no time-stamp history), e.g. after a backend reset.
  void reset() {
    monitor_.reset();
    engaged_ = false;
    reason_ = SafeModeReason::None;
    valid_ticks_ = 0;
    last_fault_ = {};
  }

  bool engaged() const { return engaged_; }
  SafeModeReason reason() const { return reason_; }
  ReadingCheck lastReadingFault() const { return last_fault_; }
  int validTicks() const { return valid_ticks_; }
  int engagements() const { return engagements_; }  ///< how often safe mode was entered
  const JointCommandT<N>& safeCommand() const { return damping_; }  ///< the damping command
  const SafetyConfig<N>& config() const { return config_; }

 private:
  SafetyConfig<N> config_;
  ReadingMonitor<N> monitor_;
  JointCommandT<N> damping_;
  bool engaged_ = false;
  SafeModeReason reason_ = SafeModeReason::None;
  ReadingCheck last_fault_{};
  int valid_ticks_ = 0;
  int engagements_ = 0;
};

}  // namespace spwbc::hardware
