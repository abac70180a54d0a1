#include "blocks/logic/logic.hpp"
#include "blocks/logic/hit_crossing.hpp"
#include "blocks/logic/logical_operator.hpp"
#include "blocks/logic/relational_operator.hpp"
#include "blocks/logic/switch.hpp"

namespace blockrun {

// The logic family (docs/diagram-format.md#48-simulinks-common-blocks): switching and comparisons; logical values are doubles, 1 and 0.
void add_logic_blocks(Registry& registry) {
  registry.add<blocks::Switch>();
  registry.add<blocks::RelationalOperator>();
  registry.add<blocks::LogicalOperator>();
  registry.add<blocks::HitCrossing>();
}

}  // namespace blockrun
