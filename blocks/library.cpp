#include "blocks/library.hpp"

#include "blocks/sources/sources.hpp"
#include "blocks/math/math.hpp"
#include "blocks/discrete/discrete.hpp"
#include "blocks/continuous/continuous.hpp"
#include "blocks/logic/logic.hpp"
#include "blocks/lookup/lookup.hpp"
#include "blocks/sinks/sinks.hpp"
#include "blocks/structure/structure.hpp"
#include "blocks/robotics/robotics.hpp"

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
