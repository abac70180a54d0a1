// The standard block library (docs/diagram-format.md#4-the-block-library): every family's
// registration, a folder per family (blocks/<family>/<family>.hpp).
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

// Every family.
void add_standard_blocks(Registry& registry);
// A registry holding the standard library.
Registry standard_registry();

}  // namespace blockrun
