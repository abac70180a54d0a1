// The robotics (kinematics: robotics.cpp; dynamics: dynamics_blocks.cpp) family's registration: adds its block types to a registry.
#pragma once

#include "engine/registry.hpp"

namespace blockrun {

void add_robotics_blocks(Registry& registry);
void add_dynamics_blocks(Registry& registry);

}  // namespace blockrun
