// The standard block library (spec section 4), a folder per family.
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

void add_source_blocks(Registry& registry);     // blocks/sources/sources.cpp
void add_math_blocks(Registry& registry);       // blocks/math/math.cpp
void add_discrete_blocks(Registry& registry);   // blocks/discrete/discrete.cpp
void add_continuous_blocks(Registry& registry); // blocks/continuous/continuous.cpp
void add_logic_blocks(Registry& registry);      // blocks/logic/logic.cpp
void add_lookup_blocks(Registry& registry);     // blocks/lookup/lookup.cpp
void add_sink_blocks(Registry& registry);       // blocks/sinks/sinks.cpp
void add_structure_blocks(Registry& registry);  // blocks/structure/structure.cpp
void add_robotics_blocks(Registry& registry);   // blocks/robotics/robotics.cpp
void add_dynamics_blocks(Registry& registry);   // blocks/robotics/dynamics_blocks.cpp
// Simulink's and bdsim's names for the blocks above, for the refusal of an unknown type
// (Registry::add_alias_hint); added after the families, whose types they name.
void add_foreign_names(Registry& registry);     // blocks/foreign_names.cpp

// Every family above, and the foreign names.
void add_standard_blocks(Registry& registry);
// A registry holding the standard library.
Registry standard_registry();

}  // namespace blockrun
