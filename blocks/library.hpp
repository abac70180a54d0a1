// The standard block library (docs/diagram-format.md#4-the-block-library): every family's
// registration, a folder per family (blocks/<family>/<family>.hpp).
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

// Simulink's and bdsim's names for the standard blocks, for the refusal of an unknown type
// (Registry::add_alias_hint); added after the families, whose types they name.
void add_foreign_names(Registry& registry);  // blocks/foreign_names.cpp

// Every family (blocks/<family>/<family>.hpp), and the foreign names.
void add_standard_blocks(Registry& registry);
// A registry holding the standard library.
Registry standard_registry();

}  // namespace blockrun
