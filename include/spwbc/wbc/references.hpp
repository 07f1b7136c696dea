#pragma once
/// @file references.hpp
/// What the whole-body controller tracks in one tick (Table I, eqs. 18-19): the active contact
/// mode, a reference per operational frame, a desired wrench per contact, a posture and a CoM
/// reference. Which of them a tick reads is decided by the task stack (wbc/tasks.hpp).
#include <array>

#include "spwbc/spatial.hpp"
#include "spwbc/wbc/description.hpp"

namespace spwbc::wbc {

/// Reference of an operational frame, world frame: pose, [ω; ṗ] and the feed-forward [ω̇; p̈] of
/// the frame origin (ReferenceFrame::LocalWorldAligned).
struct FrameReference {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();
  Motion twist = Motion::Zero();   ///< [ω; ṗ]
  Motion accel = Motion::Zero();   ///< [ω̇; p̈] feed-forward
};

/// Diagonal PD gains of eq. 18 (stiffness K_p, damping K_d) for angular and linear parts.
struct PdGains {
  Vector3 kp_ang = Vector3::Constant(100), kd_ang = Vector3::Constant(20);
  Vector3 kp_lin = Vector3::Constant(100), kd_lin = Vector3::Constant(20);
  static PdGains uniform(Scalar kp, Scalar kd) {
    return {Vector3::Constant(kp), Vector3::Constant(kd), Vector3::Constant(kp), Vector3::Constant(kd)};
  }
};

/// Desired task-space acceleration from the PD law of eq. 18, [ω̇; p̈] world:
///   ω̇ = K_p,ω log(R_ref Rᵀ) + K_d,ω (ω_ref − ω) + ω̇_ref,   p̈ = K_p (p_ref − p) + K_d (ṗ_ref − ṗ) + p̈_ref.
/// (The paper writes log(E_b E_bᵀ^mpc); with world-frame angular velocities the error rotation
/// that the PD law must reduce is R_ref Rᵀ.)
inline Motion pdAcceleration(const SE3& X, const Motion& twist, const FrameReference& ref, const PdGains& k) {
  Motion a;
  a.head<3>() = k.kp_ang.cwiseProduct(log3(ref.R * X.R.transpose())) +
                k.kd_ang.cwiseProduct(ref.twist.head<3>() - twist.head<3>()) + ref.accel.head<3>();
  a.tail<3>() = k.kp_lin.cwiseProduct(ref.p - X.p) + k.kd_lin.cwiseProduct(ref.twist.tail<3>() - twist.tail<3>()) +
                ref.accel.tail<3>();
  return a;
}

/// Everything a controller of description D tracks in one tick.
template <RobotDescription D>
struct References {
  static constexpr int NF = D::Frames::N, NCT = D::Contacts::N;
  static constexpr int NQ = D::Tree::NQ, NV = D::Tree::NV;
  int mode = 0;                                     ///< id in D::Modes
  std::array<FrameReference, std::size_t(NF)> frame{};  ///< per frame id (frame tasks, open contacts)
  std::array<Force, std::size_t(NCT)> wrench{};     ///< desired [n; f] per contact, world axes, about
                                                    ///< the contact frame's origin (eq. 19)
  Vec<NQ> q = Vec<NQ>::Zero();                      ///< posture reference (JointPosture), full tree
  Vec<NV> v = Vec<NV>::Zero();                      ///< posture velocity reference
  FrameReference com;                               ///< centre of mass: p, twist.tail (ċ), accel.tail (c̈)

  References() {
    for (auto& w : wrench) w.setZero();
  }
};

}  // namespace spwbc::wbc
