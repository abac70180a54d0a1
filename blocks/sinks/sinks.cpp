#include "blocks/sinks/sinks.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "blocks/sinks/arm_animation.hpp"
#include "blocks/sinks/scope.hpp"
#include "blocks/sinks/terminator.hpp"
#include "blocks/sinks/to_workspace.hpp"

namespace blockrun {

void add_sink_blocks(Registry& registry) {
  registry.add<blocks::ToWorkspace>();
  registry.add<blocks::Scope>();
  registry.add<blocks::ArmAnimation>();
  blocks::add_robot_definitions(registry);  // ArmAnimation names a robot
  registry.add<blocks::Terminator>();
}

}  // namespace blockrun
