#pragma once
/// @file model.hpp
/// Model layer: joint types, compile-time trees, Model (parameters), Data (workspaces),
/// configuration-space operations.
#include "spwbc/model/configuration.hpp"
#include "spwbc/model/data.hpp"
#include "spwbc/model/joints.hpp"
#include "spwbc/model/model.hpp"
#include "spwbc/model/tree.hpp"
