#pragma once
/// @file hardware.hpp
/// The hardware-interface layer (docs/hardware.md): the RobotInterface concept and its reading /
/// command structs, reading checks, safe mode, the state update and the drive law. No header here
/// needs a simulator; the MuJoCo backend lives in examples/sim/.
#include "spwbc/hardware/drive.hpp"
#include "spwbc/hardware/reading_check.hpp"
#include "spwbc/hardware/robot_interface.hpp"
#include "spwbc/hardware/safe_mode.hpp"
#include "spwbc/hardware/state_update.hpp"
