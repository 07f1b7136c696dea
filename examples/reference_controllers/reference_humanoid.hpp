#pragma once
/// @file reference_humanoid.hpp
/// The reference humanoid's three controllers (RD-WBC, FD-WBC, DMC) as extern templates, compiled
/// once in spwbc_reference_controllers (reference_controllers.cpp); see reference_biped.hpp.
#include <spwbc/robots/humanoid_wbc.hpp>

#include "reference_estimator.hpp"

#ifndef SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::RD,
                                      spwbc::robots::HumanoidStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::FD,
                                      spwbc::robots::HumanoidStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::DMC,
                                      spwbc::robots::HumanoidStack>;
#endif
