#pragma once
/// @file estimation.hpp
/// The state-estimation layer (docs/estimation.md): the IMU + leg-kinematics EKF of Bloesch et al.
/// 2013, the kinematic foot measurement through the loops, contact flags from normal forces, the
/// gate that keeps a turning stance sole out of the update.
#include "spwbc/estimation/bloesch_ekf.hpp"
#include "spwbc/estimation/contact_detector.hpp"
#include "spwbc/estimation/foot_kinematics.hpp"
#include "spwbc/estimation/sole_rotation_gate.hpp"
#include "spwbc/estimation/status.hpp"
