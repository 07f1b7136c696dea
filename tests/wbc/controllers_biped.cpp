// The reference biped's three controllers, instantiated once for the whole test binary (the other
// translation units see them as extern templates through wbc_fixture.hpp).
#include "wbc_fixture.hpp"

template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::RD, spwbc::robots::BipedStack>;
template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::FD, spwbc::robots::BipedStack>;
template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::DMC, spwbc::robots::BipedStack>;
