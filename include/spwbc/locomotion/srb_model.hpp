#pragma once
/// @file srb_model.hpp
/// Single-rigid-body (SRB) model of a legged robot for the centroidal MPC (docs/locomotion.md,
/// eqs. M1-M3): total mass, rotational inertia about the CoM in body axes, the CoM in the body
/// (pelvis) frame, and gravity; built from a full tree model at a nominal configuration by summing
/// the link inertias. Also the Z-Y-X Euler angles Θ = (roll, pitch, yaw) of the MPC state.
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/locomotion/swing.hpp"

#include <cmath>

namespace spwbc::locomotion {

struct SrbModel {
  Scalar mass = 60.0;
  Matrix3 inertia = Vector3(4.0, 3.5, 1.2).asDiagonal();  ///< about the CoM, body axes
  Vector3 com_in_body = Vector3::Zero();                    ///< CoM in the body frame
  Vector3 gravity = Vector3(0, 0, -9.81);
};

/// SRB of a tree at configuration q: mass and CoM from Σ oMi I_i (the composite inertia of all
/// links in the world frame), inertia about the CoM rotated into the axes of body `body`.
template <class Tree>
SrbModel srbModelFromTree(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, int body = 0) {
  forwardKinematics(model, data, q);
  Inertia Y;
  for (int i = 0; i < Tree::NB; ++i) Y += model.inertia[std::size_t(i)].transformed(data.oMi[std::size_t(i)]);
  const SE3& oMb = data.oMi[std::size_t(body)];
  SrbModel srb;
  srb.mass = Y.m;
  srb.inertia = oMb.R.transpose() * Y.inertiaAboutCom() * oMb.R;
  srb.com_in_body = oMb.actInvPoint(Y.com());
  srb.gravity = model.gravity;
  return srb;
}

/// R = Rz(yaw) Ry(pitch) Rx(roll) from Θ = (roll, pitch, yaw).
inline Matrix3 rotationFromEulerZYX(const Vector3& th) {
  return (Eigen::AngleAxis<Scalar>(th.z(), Vector3::UnitZ()) * Eigen::AngleAxis<Scalar>(th.y(), Vector3::UnitY()) *
          Eigen::AngleAxis<Scalar>(th.x(), Vector3::UnitX()))
      .toRotationMatrix();
}
/// Θ = (roll, pitch, yaw) of R = Rz Ry Rx, pitch in [-pi/2, pi/2]; yaw is unwrapped to within pi
/// of `yaw_near` so that the MPC state stays continuous across +-pi.
inline Vector3 eulerZYXFromRotation(const Matrix3& R, Scalar yaw_near = 0.0) {
  const Scalar pitch = std::asin(R(2, 0) < -1.0 ? 1.0 : (R(2, 0) > 1.0 ? -1.0 : -R(2, 0)));
  const Scalar roll = std::atan2(R(2, 1), R(2, 2));
  Scalar yaw = yawOf(R);
  if (std::isfinite(yaw_near)) yaw = yaw_near + wrapAngle(yaw - yaw_near);
  return Vector3(roll, pitch, yaw);
}

}  // namespace spwbc::locomotion
