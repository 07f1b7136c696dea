#pragma once
/// @file status.hpp
/// Outcome of one controller tick.
#include <cstdint>

namespace spwbc::wbc {

enum class WbcStatus : std::uint8_t {
  Ok,               ///< the HQP solved every level; torques are the solution's (eq. 16)
  Degraded,         ///< a lower-priority level (>= 1) failed: the torques solve the levels above it,
                    ///< so level 0 (dynamics, contacts, torque and friction limits) still holds
  NonFiniteInput,   ///< NaN/Inf in the state or the references: fallback torques
  InvalidInput,     ///< finite but invalid input (a base quaternion far from unit norm, a reference
                    ///< rotation that is not a rotation, joint speeds or references beyond the
                    ///< ControllerSettings bounds): fallback torques
  LoopsOpen,        ///< the state's loop-closure residual φ_l(q) (eqs. 1-2) exceeds
                    ///< ControllerSettings::max_loop_residual: fallback torques
  InvalidMode,      ///< the references' contact mode is not a mode of the description: fallback
  QpFailed,         ///< the HQP returned a failure status at level 0: fallback torques
  NonFiniteOutput,  ///< the solution produced non-finite torques (should not happen): fallback
  MappingFailed,    ///< DMC only: the mechanism Jacobian was singular: fallback torques
};

constexpr const char* to_string(WbcStatus s) {
  switch (s) {
    case WbcStatus::Ok: return "ok";
    case WbcStatus::Degraded: return "degraded";
    case WbcStatus::NonFiniteInput: return "non-finite-input";
    case WbcStatus::InvalidInput: return "invalid-input";
    case WbcStatus::LoopsOpen: return "loops-open";
    case WbcStatus::InvalidMode: return "invalid-mode";
    case WbcStatus::QpFailed: return "qp-failed";
    case WbcStatus::NonFiniteOutput: return "non-finite-output";
    case WbcStatus::MappingFailed: return "mapping-failed";
  }
  return "unknown";
}

}  // namespace spwbc::wbc
