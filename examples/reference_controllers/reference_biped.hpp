#pragma once
/// @file reference_biped.hpp
/// The reference biped's three controllers (RD-WBC, FD-WBC, DMC) as extern templates, compiled
/// once in spwbc_reference_controllers (reference_controllers.cpp). A translation unit that runs
/// only the biped includes this header instead of reference_controllers.hpp: each extern class
/// declaration instantiates the class definition (its modes' fixed-size problems), about 6 s of
/// GCC per controller and translation unit (docs/benchmarks.md, compile cost).
#include <spwbc/robots/biped_wbc.hpp>

#include "reference_estimator.hpp"

#ifndef SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::RD, spwbc::robots::BipedStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::FD, spwbc::robots::BipedStack>;
extern template class spwbc::wbc::Wbc<spwbc::robots::BipedDescription, spwbc::wbc::Formulation::DMC, spwbc::robots::BipedStack>;
#endif
