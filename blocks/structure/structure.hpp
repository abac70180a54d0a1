// The structure (Subsystem, Inport, Outport) family's registration: adds its block types to a registry.
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

void add_structure_blocks(Registry& registry);

}  // namespace blockrun
