#pragma once
/// @file algorithms.hpp
/// Rigid-body algorithms: forward kinematics, Jacobians, bias accelerations, RNEA, CRBA, CoM, and
/// computeAllTerms (all of a tick's terms in one pass).
#include "spwbc/algorithms/all_terms.hpp"
#include "spwbc/algorithms/bias_acceleration.hpp"
#include "spwbc/algorithms/center_of_mass.hpp"
#include "spwbc/algorithms/crba.hpp"
#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/algorithms/rnea.hpp"
