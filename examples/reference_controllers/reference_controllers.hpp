#pragma once
/// @file reference_controllers.hpp
/// The reference robots' six controllers (biped and humanoid × RD-WBC, FD-WBC, DMC) as extern
/// templates: reference_controllers.cpp instantiates each robot's three in one translation unit
/// (library spwbc_reference_controllers), and the benchmarks and the tests link that library
/// instead of compiling a controller again. This is also the pattern for a firmware: one .cpp
/// holds `template class wbc::Wbc<...>;`, every other file sees the extern declarations. One
/// robot's: reference_biped.hpp, reference_humanoid.hpp. The two-foot base estimator likewise
/// (reference_estimator.hpp).
#include "reference_biped.hpp"
#include "reference_humanoid.hpp"
