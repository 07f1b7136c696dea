#pragma once
/// @file estimation.hpp
/// The state-estimation layer (docs/estimation.md): the IMU + leg-kinematics EKF of Bloesch et al.
/// 2013 and the kinematic foot measurement through the loops.
#include "spwbc/estimation/bloesch_ekf.hpp"
#include "spwbc/estimation/foot_kinematics.hpp"
#include "spwbc/estimation/status.hpp"
