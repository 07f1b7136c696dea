#pragma once
/// @file references.hpp
/// Task references, gains and weights of the whole-body controllers (Table I, eqs. 18-19).
#include "spwbc/spatial.hpp"
#include "spwbc/wbc/contact_phase.hpp"

namespace spwbc::wbc {

/// Reference of a floating body (the pelvis, eq. 18) or of a swing foot, world frame:
/// pose, [ω; ṗ] and [ω̇; p̈] of the frame origin (ReferenceFrame::LocalWorldAligned).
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
};

/// Everything the WBC tracks in one tick.
struct WbcReferences {
  ContactPhase phase = ContactPhase::DS;
  FrameReference body;                  ///< pelvis (eq. 18)
  FrameReference foot[2];               ///< swing feet (ignored for feet in contact)
  Force wrench[2] = {Force::Zero(), Force::Zero()};  ///< desired contact wrench [n; f] per foot,
                                                     ///< world axes, about the sole centre (eq. 19)
};

/// Gains and task weights. Within a priority level, rows are scaled by their weight.
struct WbcSettings {
  PdGains body_gains;
  PdGains swing_gains{Vector3::Constant(200), Vector3::Constant(30), Vector3::Constant(400), Vector3::Constant(40)};
  Scalar w_passive_torque = 10.0;   ///< level 1: zero torque at passive joints (eq. 14)
  Scalar w_body = 1.0;              ///< level 1: body motion (eq. 18)
  Scalar w_swing = 1.0;             ///< level 2: swing foot motion
  Scalar w_force = 1e-2;            ///< level 2: contact wrench tracking (eq. 19)
  Scalar w_loop_force = 1e-3;       ///< level 2: loop-force minimisation
  Scalar max_pyramid_coefficient = 2000.0;  ///< λ̄ of eq. 15 [N]
  int fallback_hold_ticks = 20;     ///< ticks the last good torques are held on failure, then zero
};

}  // namespace spwbc::wbc
