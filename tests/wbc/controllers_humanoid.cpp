// The humanoid's three controllers, instantiated once for the whole test binary (the other
// translation units see them as extern templates through humanoid_fixture.hpp).
#include "humanoid_fixture.hpp"

template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::RD, spwbc::robots::HumanoidStack>;
template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::FD, spwbc::robots::HumanoidStack>;
template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::DMC, spwbc::robots::HumanoidStack>;
