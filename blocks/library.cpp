#include "blocks/library.hpp"

namespace blockrun {

void add_standard_blocks(Registry& registry) {
  add_source_blocks(registry);
  add_math_blocks(registry);
  add_discrete_blocks(registry);
  add_continuous_blocks(registry);
  add_logic_blocks(registry);
  add_lookup_blocks(registry);
  add_sink_blocks(registry);
  add_structure_blocks(registry);
  add_robotics_blocks(registry);
  add_dynamics_blocks(registry);
  add_foreign_names(registry);
}

Registry standard_registry() {
  Registry registry;
  add_standard_blocks(registry);
  return registry;
}

}  // namespace blockrun
