#pragma once
/// @file contact_detector.hpp
/// Contact flags of the estimator's foot updates from the normal forces of the feet (the WBC's
/// contact wrenches of the last tick, or force sensors): a foot is in contact once its normal
/// force has stayed above `on` for `debounce` consecutive ticks (a touchdown settles before the
/// foot is anchored), and leaves contact as soon as it falls below `off` (hysteresis, off < on).
/// A gait schedule can AND its own flags with these.
#include <array>
#include <cmath>

#include "spwbc/config.hpp"

namespace spwbc::estimation {

template <int NF>
struct ContactDetector {
  Scalar on = 60.0;   ///< [N] normal force to enter contact
  Scalar off = 30.0;  ///< [N] below it the foot is not in contact
  int debounce = 10;  ///< ticks above `on` before contact

  /// One tick: normal forces (non-finite counts as no force) → flags.
  const std::array<bool, std::size_t(NF)>& update(const std::array<Scalar, std::size_t(NF)>& normal_force) {
    for (std::size_t i = 0; i < std::size_t(NF); ++i) {
      const Scalar f = std::isfinite(normal_force[i]) ? normal_force[i] : 0;
      if (f < off) {
        contact[i] = false;
        count[i] = 0;
      } else if (f > on && !contact[i] && ++count[i] >= debounce) {
        contact[i] = true;
      }
    }
    return contact;
  }
  void reset(bool in_contact = false) {
    contact.fill(in_contact);
    count.fill(0);
  }

  std::array<bool, std::size_t(NF)> contact{};
  std::array<int, std::size_t(NF)> count{};
};

}  // namespace spwbc::estimation
