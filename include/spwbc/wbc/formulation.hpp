#pragma once
/// @file formulation.hpp
/// Which optimisation problem a whole-body controller solves (Sec. IV).
#include <cstdint>

namespace spwbc::wbc {

enum class Formulation : std::uint8_t {
  FD,      ///< full-dimensional WBC: ξ = [v̇, λ_l, λ_c], with the loop-acceleration rows (eq. 6)
  RD,      ///< reduced-dimensional WBC (Sec. IV-C): ξ = [v̇_bs, λ_l, λ_c], parallel v̇ = 0, no eq. 6
  DMC,     ///< decoupled mapping control (Fig. 3): a Serial WBC on the derived serial model, then
           ///< the driven joints' torques mapped to the motors through the mechanism Jacobian
  Serial,  ///< the serial WBC inside DMC: serial model, ξ = [v̇, λ_c], no loops
};

constexpr const char* to_string(Formulation f) {
  switch (f) {
    case Formulation::FD: return "FD";
    case Formulation::RD: return "RD";
    case Formulation::DMC: return "DMC";
    case Formulation::Serial: return "Serial";
  }
  return "?";
}

}  // namespace spwbc::wbc
