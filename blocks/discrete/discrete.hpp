// The discrete family's registration: adds its block types to a registry.
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

void add_discrete_blocks(Registry& registry);

}  // namespace blockrun
