#pragma once
/// @file spatial.hpp
/// Spatial algebra layer: skew, SO(3) exp/log, motion/force vectors and cross products,
/// rigid (Plücker) transforms, spatial inertia.
#include "spwbc/spatial/inertia.hpp"
#include "spwbc/spatial/motion.hpp"
#include "spwbc/spatial/se3.hpp"
#include "spwbc/spatial/skew.hpp"
#include "spwbc/spatial/so3.hpp"
