#pragma once
/// @file status.hpp
/// Status of one step (prediction or foot update) of the floating-base estimator.
#include <cstdint>

namespace spwbc::estimation {

enum class EstimatorStatus : std::uint8_t {
  Ok,               ///< prediction done / foot measurement fused
  NoContact,        ///< foot update: the foot is not in contact, nothing fused
  Anchored,         ///< foot update: touchdown (or re-anchoring after a slip): the foot state was
                    ///< re-initialised from the kinematics, nothing else changed
  RejectedOutlier,  ///< foot update: Mahalanobis gate failed (slip); state kept, foot covariance inflated
  InvalidInput,     ///< non-finite or out-of-range input: the step was skipped, the state kept
  Diverged,         ///< the state or covariance became non-finite or too large: state restored to the
                    ///< last good one, covariance reset to the initial one, every foot re-anchored
  NotInitialized,   ///< initialize() was not called
};

constexpr const char* to_string(EstimatorStatus s) {
  switch (s) {
    case EstimatorStatus::Ok: return "ok";
    case EstimatorStatus::NoContact: return "no-contact";
    case EstimatorStatus::Anchored: return "anchored";
    case EstimatorStatus::RejectedOutlier: return "rejected-outlier";
    case EstimatorStatus::InvalidInput: return "invalid-input";
    case EstimatorStatus::Diverged: return "diverged";
    case EstimatorStatus::NotInitialized: return "not-initialized";
  }
  return "unknown";
}

}  // namespace spwbc::estimation
