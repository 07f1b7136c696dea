#pragma once
/// @file contact_phase.hpp
/// The contact phases of a two-footed robot, named as in the paper's Table V: double support
/// (DS), left support (LS), right support (RS), no support (NS). Their values are the mode ids of
/// description.hpp's BipedalModes (contacts 0 = left sole, 1 = right sole), so
/// `ref.mode = int(ContactPhase::LS)` selects that mode's fixed-size HQP.
#include <cstdint>

#include "spwbc/wbc/formulation.hpp"

namespace spwbc::wbc {

enum class ContactPhase : std::uint8_t { DS = 0, LS = 1, RS = 2, NS = 3 };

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

}  // namespace spwbc::wbc
