#pragma once
/// @file sole_rotation_gate.hpp
/// Keeps a turning stance sole out of the estimator's foot update. The filter's contact point is
/// the sole's centre; a sole that turns (slaps flat at an impact, rolls onto an edge) moves that
/// point although the foot "is in contact". The gate compares each sole's world orientation with
/// the one W ticks before and calls the sole still while the rotation angle between them is at
/// most `max_rate` · W · dt, i.e. while its mean angular speed over the window is ≤ `max_rate`.
/// Over a window rather than one tick: the encoders' quantum (3.8e-4 rad) reads 0.38 rad/s in a
/// single 1 ms tick but 0.04 rad/s over 10 ticks. Until W orientations have been seen a sole is
/// still. Fixed size; the only state is a ring of W rotations per sole (no counter that grows).
///
///   SoleRotationGate<2> gate;                 // W = 10, max_rate = 0.6 rad/s
///   const auto& still = gate.update({R_w_sole0, R_w_sole1}, dt);   // world orientations
///   ekf.update(i, contact[i] && still[i], ...);
#include <array>
#include <cstddef>

#include "spwbc/config.hpp"
#include "spwbc/spatial/so3.hpp"

namespace spwbc::estimation {

template <int NF, int W = 10>
struct SoleRotationGate {
  static_assert(NF > 0 && W > 0, "SoleRotationGate needs at least one sole and a window of one tick");
  Scalar max_rate = 0.6;  ///< [rad/s] mean angular speed over the window above which a sole turns

  /// One tick: the soles' world orientations → still[i] (true: use sole i as a fixed point).
  const std::array<bool, std::size_t(NF)>& update(const std::array<Matrix3, std::size_t(NF)>& R_world_sole, Scalar dt) {
    for (std::size_t i = 0; i < std::size_t(NF); ++i) {
      // ring[slot] holds the orientation W ticks ago once the ring is full
      still[i] = filled < W || log3(ring[i][std::size_t(slot)].transpose() * R_world_sole[i]).norm() <= max_rate * W * dt;
      ring[i][std::size_t(slot)] = R_world_sole[i];
    }
    slot = (slot + 1) % W;
    if (filled < W) ++filled;
    return still;
  }
  /// Forgets the history (after a reset of the estimator): every sole is still for the next W ticks.
  void reset() {
    slot = 0;
    filled = 0;
    still.fill(true);
  }

  std::array<std::array<Matrix3, std::size_t(W)>, std::size_t(NF)> ring{};
  std::array<bool, std::size_t(NF)> still{};
  int slot = 0;    ///< ring index of this tick's orientation, in [0, W)
  int filled = 0;  ///< orientations seen, saturating at W
};

}  // namespace spwbc::estimation
