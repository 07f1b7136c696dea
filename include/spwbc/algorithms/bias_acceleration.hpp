#pragma once
/// @file bias_acceleration.hpp
/// The bias term J̇v of a frame Jacobian: d/dt (J(q) v) = J v̇ + J̇ v, i.e. the frame's
/// acceleration at v̇ = 0, consistent with getFrameJacobian for the same ReferenceFrame:
///   Local:             the spatial acceleration of the frame in frame axes, fX_b a_b
///   World:             the spatial acceleration at the world origin, oX_b a_b
///   LocalWorldAligned: the classical acceleration [ω̇; p̈] in world axes,
///                      R_f [ω̇_f; a_f,lin + ω_f × v_f,lin]
/// Call computeBiasAccelerations(model, data, q, v) first (data.a then holds the accelerations at
/// v̇ = 0). Used for contacts (eq. 17) and task accelerations (eq. 18).
#include "spwbc/algorithms/kinematics.hpp"

namespace spwbc {

template <class Tree>
Motion frameBiasAcceleration(const Model<Tree>&, const Data<Tree>& data, int body, const SE3& placement,
                             ReferenceFrame frame) {
  const std::size_t b = std::size_t(body);
  switch (frame) {
    case ReferenceFrame::World:
      return data.oMi[b].actMotion(data.a[b]);
    case ReferenceFrame::Local:
      return placement.actInvMotion(data.a[b]);
    case ReferenceFrame::LocalWorldAligned:
    default: {
      const Motion af = placement.actInvMotion(data.a[b]);
      const Motion vf = placement.actInvMotion(data.v[b]);
      const Matrix3 R = data.oMi[b].R * placement.R;
      Motion r;
      r.head<3>().noalias() = R * af.head<3>();
      r.tail<3>().noalias() = R * (af.tail<3>() + vf.head<3>().cross(vf.tail<3>()));
      return r;
    }
  }
}

/// Classical acceleration bias of a point fixed on a body (point in body coordinates), world axes:
/// p̈ = Jp v̇ + pointBiasAcceleration.
template <class Tree>
Vector3 pointBiasAcceleration(const Model<Tree>& model, const Data<Tree>& data, int body, const Vector3& point) {
  return frameBiasAcceleration(model, data, body, SE3(Matrix3::Identity(), point), ReferenceFrame::LocalWorldAligned)
      .template tail<3>();
}

}  // namespace spwbc
