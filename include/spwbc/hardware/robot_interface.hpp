#pragma once
/// @file robot_interface.hpp
/// The read/write cycle of a robot (Fig. 5): what a backend (MuJoCo, a real robot's bus)
/// delivers each control tick and what it accepts back. Plain fixed-size structs, no heap.
///
///   RobotReadingT<N>  time stamp, N actuated joint positions / velocities (motor side: for the
///                     ankle motors the crank angles, not ankle pitch / roll), the IMU, and, where
///                     the backend has it (simulation, motion capture), the ground-truth base state.
///   JointCommandT<N>  one command per actuated joint as low-level drives accept it:
///                     q_des, v_des, τ_ff, kp, kd; the drive applies drive.hpp's driveTorque().
///   RobotInterface    the concept a backend satisfies: read(), write(cmd), period().
///
/// Joint order: Tree::actuated_v (ascending velocity index). For the reference biped that is
///   l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_motor_a, l_motor_b, then the same for the right.
/// Nothing here names a robot: the robot is the template parameter (N, Tree or the loop set).
/// Conventions (docs/conventions.md): base pose [p_world (3); quat (x, y, z, w)], base twist
/// [ω_body; v_body] with v_body = Rᵀ ṗ, exactly the free-flyer's q / v segments.
#include <array>
#include <concepts>

#include "spwbc/config.hpp"
#include "spwbc/model/model.hpp"

namespace spwbc::hardware {

/// The IMU, mounted at (and aligned with) the base body frame.
struct ImuReading {
  Quaternion quat = Quaternion::Identity();  ///< base orientation, world ← base (Eigen storage x, y, z, w)
  Vector3 gyro = Vector3::Zero();            ///< angular velocity in the base frame [rad/s]
  Vector3 acc = Vector3::Zero();             ///< specific force (p̈ − g) in the base frame [m/s²]; +9.81 z at rest
};

/// One reading of the robot; N = number of actuated joints.
template <int N>
struct RobotReadingT {
  static constexpr int kNumJoints = N;
  Scalar time = 0;                             ///< time stamp [s] (backend clock); must advance every tick
  Vec<N> q_act = Vec<N>::Zero();               ///< actuated joint positions [rad], Tree::actuated_v order
  Vec<N> v_act = Vec<N>::Zero();               ///< actuated joint velocities [rad/s]
  ImuReading imu;
  bool has_ground_truth = false;               ///< base_pose / base_twist are valid
  Vec<7> base_pose = (Vec<7>() << 0, 0, 0, 0, 0, 0, 1).finished();  ///< [p_world; x y z w]
  Vec<6> base_twist = Vec<6>::Zero();          ///< [ω_body; v_body]
};

/// One command per actuated joint (Tree::actuated_v order). Zero-initialised: no torque.
template <int N>
struct JointCommandT {
  static constexpr int kNumJoints = N;
  Vec<N> q_des = Vec<N>::Zero();   ///< position target [rad] (SPIK output for the ankle motors)
  Vec<N> v_des = Vec<N>::Zero();   ///< velocity target [rad/s]
  Vec<N> tau_ff = Vec<N>::Zero();  ///< feed-forward torque [N·m] (the WBC torques)
  Vec<N> kp = Vec<N>::Zero();      ///< position gain [N·m/rad], ≥ 0
  Vec<N> kd = Vec<N>::Zero();      ///< velocity gain [N·m·s/rad], ≥ 0
};

/// Every number finite and both gains non-negative.
template <int N>
inline bool isValid(const JointCommandT<N>& c) {
  return c.q_des.allFinite() && c.v_des.allFinite() && c.tau_ff.allFinite() && c.kp.allFinite() &&
         c.kd.allFinite() && (c.kp.array() >= 0).all() && (c.kd.array() >= 0).all();
}

/// The reading and command of a robot with spanning tree `Tree` (robots/biped_hardware.hpp names
/// the reference biped's: RobotReading, JointCommand).
template <class Tree>
using RobotReadingFor = RobotReadingT<Tree::NV_ACTUATED>;
template <class Tree>
using JointCommandFor = JointCommandT<Tree::NV_ACTUATED>;

/// A robot backend: `R::kNumActuated` joints; `read()` returns the latest reading (never blocks
/// longer than a tick), `write(cmd)` hands one command per joint to the drives (it is applied
/// until the next write), `period()` is the nominal control period [s]. How time advances is the
/// backend's business: a simulator steps when told (MujocoBackend::step()), a real robot's cycle
/// is paced by its bus clock.
template <class R>
concept RobotInterface =
    requires { { R::kNumActuated } -> std::convertible_to<int>; } &&
    requires(R& robot, const R& crobot, const JointCommandT<R::kNumActuated>& cmd) {
      { robot.read() } -> std::convertible_to<RobotReadingT<R::kNumActuated>>;
      robot.write(cmd);
      { crobot.period() } -> std::convertible_to<Scalar>;
    };

// ---------------------------------------------------------------------------------------------
// Actuated-joint maps of a tree (compile time) and their limits from a Model.

namespace detail {
template <class Tree>
constexpr bool actuatedAreOneDof() {
  for (int k : Tree::actuated_v) {
    const int b = Tree::bodyOfV(k);
    if (Tree::nqs[std::size_t(b)] != 1 || Tree::nvs[std::size_t(b)] != 1) return false;
  }
  return true;
}
}  // namespace detail

/// q index of each actuated DoF (Tree::actuated_v order). Actuated joints must be 1-DoF.
template <class Tree>
inline constexpr std::array<int, Tree::NV_ACTUATED> actuated_q = [] {
  static_assert(detail::actuatedAreOneDof<Tree>(), "actuated joints must be 1-DoF (revolute)");
  std::array<int, Tree::NV_ACTUATED> r{};
  for (int i = 0; i < Tree::NV_ACTUATED; ++i)
    r[std::size_t(i)] = Tree::idx_q[std::size_t(Tree::bodyOfV(Tree::actuated_v[std::size_t(i)]))];
  return r;
}();

/// Body index of each actuated DoF (its name is model.names[body]).
template <class Tree>
inline constexpr std::array<int, Tree::NV_ACTUATED> actuated_body = [] {
  std::array<int, Tree::NV_ACTUATED> r{};
  for (int i = 0; i < Tree::NV_ACTUATED; ++i) r[std::size_t(i)] = Tree::bodyOfV(Tree::actuated_v[std::size_t(i)]);
  return r;
}();

/// Limits of the actuated joints, Tree::actuated_v order.
template <class Tree>
struct ActuatedLimits {
  static constexpr int N = Tree::NV_ACTUATED;
  Vec<N> q_min, q_max, v_max, effort;
};
template <class Tree>
inline ActuatedLimits<Tree> actuatedLimits(const Model<Tree>& model) {
  ActuatedLimits<Tree> l;
  for (int i = 0; i < Tree::NV_ACTUATED; ++i) {
    const int iq = actuated_q<Tree>[std::size_t(i)], iv = Tree::actuated_v[std::size_t(i)];
    l.q_min[i] = model.lowerPositionLimit[iq];
    l.q_max[i] = model.upperPositionLimit[iq];
    l.v_max[i] = model.velocityLimit[iv];
    l.effort[i] = model.effortLimit[iv];
  }
  return l;
}

}  // namespace spwbc::hardware
