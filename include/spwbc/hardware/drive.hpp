#pragma once
/// @file drive.hpp
/// The low-level drive law (Fig. 5: the WBC torques plus the SPIK positions and velocities go to
/// the joint drives): the torque a drive applies for a JointCommand, at the drive's own rate
/// (every simulation substep in MujocoBackend, the current-loop rate on hardware):
///
///     τ = clamp(τ_ff + kp (q_des − q) + kd (v_des − v), −limit, +limit)
///
/// q, v are the drive's own (motor-side) measurements. |limit| is used; an infinite limit does not
/// clamp. A non-finite result (NaN / ±inf anywhere, e.g. kp = 0 with q_des = inf, or a NaN limit)
/// gives 0 N·m: a drive never outputs garbage. The safety supervisor (safe_mode.hpp) keeps such
/// commands from reaching the drives in the first place.
#include <cmath>

#include "spwbc/hardware/robot_interface.hpp"

namespace spwbc::hardware {

/// Drive law of one joint.
inline Scalar driveTorque(Scalar q_des, Scalar v_des, Scalar tau_ff, Scalar kp, Scalar kd, Scalar q, Scalar v,
                          Scalar limit) {
  const Scalar t = tau_ff + kp * (q_des - q) + kd * (v_des - v);
  const Scalar l = std::abs(limit);
  if (!std::isfinite(t) || std::isnan(l)) return 0;
  return t > l ? l : (t < -l ? -l : t);
}

/// Drive law of every joint: q, v measured, effortLimit per joint (Tree::actuated_v order).
template <int N>
inline Vec<N> driveTorque(const JointCommandT<N>& cmd, const Vec<N>& q, const Vec<N>& v, const Vec<N>& effortLimit) {
  Vec<N> tau;
  for (int i = 0; i < N; ++i)
    tau[i] = driveTorque(cmd.q_des[i], cmd.v_des[i], cmd.tau_ff[i], cmd.kp[i], cmd.kd[i], q[i], v[i], effortLimit[i]);
  return tau;
}

}  // namespace spwbc::hardware
