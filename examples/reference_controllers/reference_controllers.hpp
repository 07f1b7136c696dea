#pragma once
/// @file reference_controllers.hpp
/// The reference robots' six controllers (biped and humanoid × RD-WBC, FD-WBC, DMC) as extern
/// templates: reference_controllers.cpp instantiates each robot's three in one translation unit
/// (library spwbc_reference_controllers), and the simulation example, the benchmarks and the tests
/// link that library instead of compiling a controller again. This is also the pattern for a
/// firmware: one .cpp holds `template class wbc::Wbc<...>;`, every other file sees this header.
/// The two-foot base estimator likewise (reference_estimator.hpp).
#include <spwbc/robots/biped_wbc.hpp>
#include <spwbc/robots/humanoid_wbc.hpp>

#include "reference_estimator.hpp"

#ifndef SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::RD, spwbc::robots::BipedStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::FD, spwbc::robots::BipedStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::DMC, spwbc::robots::BipedStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::RD,
                                      spwbc::robots::HumanoidStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::FD,
                                      spwbc::robots::HumanoidStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::HumanoidDescription, spwbc::wbc::Formulation::DMC,
                                      spwbc::robots::HumanoidStack>;
#endif
