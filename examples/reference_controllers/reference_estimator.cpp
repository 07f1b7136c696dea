// The base estimator of the reference robots (two feet), explicitly instantiated once per build;
// reference_estimator.hpp declares it extern.
#define SPWBC_REFERENCE_CONTROLLERS_INSTANTIATE
#include "reference_estimator.hpp"

template class spwbc::estimation::BloeschEkf<2>;
