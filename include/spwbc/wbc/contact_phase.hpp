#pragma once
/// @file contact_phase.hpp
/// Contact phases of a biped (Table V): double support (DS), left support (LS), right support
/// (RS), no support (NS). Each phase is a compile-time parameter of the WBC, so every QP size
/// (Table V: n_q, n_c) is a constant.
#include <cstdint>

namespace spwbc::wbc {

enum class ContactPhase : std::uint8_t { DS, LS, RS, NS };

constexpr const char* to_string(ContactPhase p) {
  switch (p) {
    case ContactPhase::DS: return "DS";
    case ContactPhase::LS: return "LS";
    case ContactPhase::RS: return "RS";
    case ContactPhase::NS: return "NS";
  }
  return "?";
}

/// Number of feet on the ground.
constexpr int numContacts(ContactPhase p) {
  return p == ContactPhase::DS ? 2 : (p == ContactPhase::NS ? 0 : 1);
}
/// Is foot `side` (0 left, 1 right) on the ground?
constexpr bool inContact(ContactPhase p, int side) {
  return p == ContactPhase::DS || (p == ContactPhase::LS && side == 0) || (p == ContactPhase::RS && side == 1);
}
/// Index of foot `side` among the feet in contact (its block of λ_c), or -1.
constexpr int contactSlot(ContactPhase p, int side) {
  if (!inContact(p, side)) return -1;
  return (p == ContactPhase::DS && side == 1) ? 1 : 0;
}

/// Which optimisation problem a controller solves.
enum class Formulation : std::uint8_t {
  FD,      ///< full-dimensional WBC: ξ = [v̇, λ_l, λ_c], with the loop-acceleration rows (eq. 6)
  RD,      ///< reduced-dimensional WBC (Sec. IV-C): ξ = [v̇_bs, λ_l, λ_c], parallel v̇ = 0, no eq. 6
  Serial,  ///< the serial WBC of DMC (Fig. 3): serial model, ξ = [v̇, λ_c], no loops
};

constexpr const char* to_string(Formulation f) {
  switch (f) {
    case Formulation::FD: return "FD";
    case Formulation::RD: return "RD";
    case Formulation::Serial: return "Serial";
  }
  return "?";
}

}  // namespace spwbc::wbc
