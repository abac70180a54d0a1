// The execution order (docs/diagram-format.md#3-time-and-execution-order): every block after the blocks that feed its direct-
// feedthrough inputs, ties in listing order. A cycle of direct-feedthrough paths is an algebraic
// loop: refused, naming its blocks in order, unless the loops are solved
// (docs/diagram-format.md#algebraic-loops): each is then placed as one unit, its blocks together.
#pragma once

#include <vector>

#include "engine/compile/flat_diagram.hpp"
#include "engine/compile/loops.hpp"

namespace blockrun {

// The flat blocks' indices in execution order (Kahn's algorithm: O(links log blocks)).
// With `loops`, the algebraic loops are solved: each is cut (cut_loop) and listed there, its
// blocks placed together in its evaluation order; a loop through an enabled or triggered
// subsystem taken whole is still refused.
std::vector<int> sort_by_feedthrough(const FlatDiagram& diagram, std::vector<AlgebraicLoop>* loops = nullptr);

}  // namespace blockrun
