#pragma once
/// @file reading_check.hpp
/// Validity checks of a RobotReading, run every tick before the reading reaches the state update
/// and the controller. A reading is rejected (and the safety supervisor of safe_mode.hpp switches
/// to joint damping) when
///   - any number is non-finite (time, joints, IMU, the ground truth if flagged valid);
///   - an actuated joint position is outside [q_min − margin, q_max + margin];
///   - an actuated joint velocity exceeds velocity_scale · v_max;
///   - the IMU quaternion's norm is off 1 by more than quat_norm_tolerance (or the ground-truth
///     base quaternion, if flagged valid);
///   - the time stamp went backwards;
///   - the time stamp did not advance for more than max_stale_ticks consecutive ticks (stale:
///     a frozen bus, a dead sensor thread). A few repeated frames are tolerated (a missed packet).
/// checkReading() is stateless (everything but the time checks); ReadingMonitor adds the time
/// stamp history. Statuses are ordered by severity of the first failed check only; the check
/// reports the first failure it meets and, for joint failures, the joint (Tree::actuated_v order).
#include <cmath>
#include <cstdint>

#include "spwbc/hardware/robot_interface.hpp"

namespace spwbc::hardware {

enum class ReadingStatus : std::uint8_t {
  Ok,
  NonFinite,           ///< NaN / inf in the time stamp, a joint, the IMU or the flagged ground truth
  PositionOutOfRange,  ///< an actuated joint beyond its position limits plus the margin
  VelocityOutOfRange,  ///< an actuated joint faster than velocity_scale · its velocity limit
  BadQuaternion,       ///< IMU (or ground-truth base) quaternion not of unit norm
  TimeWentBackwards,   ///< the time stamp decreased
  Stale,               ///< the time stamp did not advance for more than max_stale_ticks ticks
};

constexpr const char* to_string(ReadingStatus s) {
  switch (s) {
    case ReadingStatus::Ok: return "ok";
    case ReadingStatus::NonFinite: return "non-finite";
    case ReadingStatus::PositionOutOfRange: return "position-out-of-range";
    case ReadingStatus::VelocityOutOfRange: return "velocity-out-of-range";
    case ReadingStatus::BadQuaternion: return "bad-quaternion";
    case ReadingStatus::TimeWentBackwards: return "time-went-backwards";
    case ReadingStatus::Stale: return "stale";
  }
  return "unknown";
}

/// Limits and tolerances of the checks; N actuated joints.
template <int N>
struct ReadingLimits {
  Vec<N> q_min = Vec<N>::Constant(-1e10);
  Vec<N> q_max = Vec<N>::Constant(1e10);
  Vec<N> v_max = Vec<N>::Constant(1e10);
  Scalar position_margin = 0.05;       ///< [rad] beyond the joint limits (soft limits, encoder offsets)
  Scalar velocity_scale = 1.5;         ///< |v| ≤ velocity_scale · v_max
  Scalar quat_norm_tolerance = 1e-3;   ///< | ‖quat‖ − 1 |
  int max_stale_ticks = 3;             ///< consecutive non-advancing time stamps tolerated
};

/// The actuated joints' limits of a Model (Tree::actuated_v order), default margins.
template <class Tree>
inline ReadingLimits<Tree::NV_ACTUATED> readingLimits(const Model<Tree>& model) {
  const ActuatedLimits<Tree> a = actuatedLimits(model);
  ReadingLimits<Tree::NV_ACTUATED> l;
  l.q_min = a.q_min;
  l.q_max = a.q_max;
  l.v_max = a.v_max;
  return l;
}

struct ReadingCheck {
  ReadingStatus status = ReadingStatus::Ok;
  int joint = -1;  ///< offending actuated joint (Tree::actuated_v order), -1 if not a joint check
  bool ok() const { return status == ReadingStatus::Ok; }
};

namespace detail {
inline bool unitQuaternion(const Vector4& c, Scalar tol) { return std::abs(c.norm() - 1) <= tol; }
}  // namespace detail

/// Every check except the time-stamp history.
template <int N>
inline ReadingCheck checkReading(const RobotReadingT<N>& r, const ReadingLimits<N>& lim) {
  auto fail = [](ReadingStatus s, int j = -1) { return ReadingCheck{s, j}; };
  if (!std::isfinite(r.time)) return fail(ReadingStatus::NonFinite);
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(r.q_act[i]) || !std::isfinite(r.v_act[i])) return fail(ReadingStatus::NonFinite, i);
  if (!r.imu.quat.coeffs().allFinite() || !r.imu.gyro.allFinite() || !r.imu.acc.allFinite())
    return fail(ReadingStatus::NonFinite);
  if (r.has_ground_truth && (!r.base_pose.allFinite() || !r.base_twist.allFinite()))
    return fail(ReadingStatus::NonFinite);
  for (int i = 0; i < N; ++i) {
    // Written so that NaN limits fail too.
    if (!(r.q_act[i] >= lim.q_min[i] - lim.position_margin && r.q_act[i] <= lim.q_max[i] + lim.position_margin))
      return fail(ReadingStatus::PositionOutOfRange, i);
  }
  for (int i = 0; i < N; ++i)
    if (!(std::abs(r.v_act[i]) <= lim.velocity_scale * lim.v_max[i])) return fail(ReadingStatus::VelocityOutOfRange, i);
  if (!detail::unitQuaternion(r.imu.quat.coeffs(), lim.quat_norm_tolerance)) return fail(ReadingStatus::BadQuaternion);
  if (r.has_ground_truth && !detail::unitQuaternion(r.base_pose.template tail<4>(), lim.quat_norm_tolerance))
    return fail(ReadingStatus::BadQuaternion);
  return {};
}

/// checkReading() plus the time-stamp history (one monitor per robot; call once per tick).
template <int N>
class ReadingMonitor {
 public:
  ReadingMonitor() = default;
  explicit ReadingMonitor(const ReadingLimits<N>& limits) : limits_(limits) {}

  ReadingCheck check(const RobotReadingT<N>& r) {
    ReadingCheck c = checkReading(r, limits_);
    if (!c.ok()) return c;
    if (has_last_) {
      if (r.time < last_time_) return {ReadingStatus::TimeWentBackwards, -1};
      if (r.time == last_time_) {
        ++stale_ticks_;
        if (stale_ticks_ > limits_.max_stale_ticks) return {ReadingStatus::Stale, -1};
        return c;
      }
    }
    stale_ticks_ = 0;
    last_time_ = r.time;
    has_last_ = true;
    return c;
  }
  /// Forget the time-stamp history (after a backend reset).
  void reset() {
    has_last_ = false;
    stale_ticks_ = 0;
    last_time_ = 0;
  }
  int staleTicks() const { return stale_ticks_; }
  const ReadingLimits<N>& limits() const { return limits_; }
  ReadingLimits<N>& limits() { return limits_; }

 private:
  ReadingLimits<N> limits_{};
  Scalar last_time_ = 0;
  int stale_ticks_ = 0;
  bool has_last_ = false;
};

}  // namespace spwbc::hardware
