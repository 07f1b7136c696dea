#pragma once
/// @file loops.hpp
/// Kinematic loops (Sec. II of the paper): closure types, loop sets, constraints (φ, J_l, γ),
/// closed-loop solvers (forward / inverse at position, velocity, acceleration level) and the
/// mechanism templates (2RSS-1U ankle, parallelogram knee). See docs/loops.md.
#include "spwbc/loops/ankle_2rss1u.hpp"
#include "spwbc/loops/closure.hpp"
#include "spwbc/loops/constraints.hpp"
#include "spwbc/loops/loop_set.hpp"
#include "spwbc/loops/mechanism.hpp"
#include "spwbc/loops/parallelogram_knee.hpp"
#include "spwbc/loops/solvers.hpp"
#include "spwbc/model/configuration.hpp"
