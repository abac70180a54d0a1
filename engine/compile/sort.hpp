// The execution order (docs/diagram-format.md#3-time-and-execution-order): every block after the blocks that feed its direct-
// feedthrough inputs, ties in listing order. A cycle of direct-feedthrough paths is an algebraic
// loop: refused, naming its blocks in order.
#pragma once

#include <vector>

#include "engine/compile/flat_diagram.hpp"

namespace blockrun {

// The flat blocks' indices in execution order (Kahn's algorithm: O(links log blocks)).
std::vector<int> sort_by_feedthrough(const FlatDiagram& diagram);

}  // namespace blockrun
