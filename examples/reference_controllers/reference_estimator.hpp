#pragma once
/// @file reference_estimator.hpp
/// The reference robots' base estimator (estimation::BloeschEkf<2>, two feet) as an extern
/// template: reference_estimator.cpp instantiates it once per build (library
/// spwbc_reference_controllers), so the tests, benchmarks and examples that link the library do
/// not compile its fixed-size 21 × 21 products again.
#include <spwbc/estimation/bloesch_ekf.hpp>

#ifndef SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
extern template class spwbc::estimation::BloeschEkf<2>;
#endif
