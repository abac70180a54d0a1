// The last compile pass: one arena for every output's values, each input bound to its source's
// slot, and the blocks moved into the Program in execution order.
#pragma once

#include <vector>

#include "engine/compile/flat_diagram.hpp"
#include "engine/compile/program.hpp"

namespace blockrun {

void allocate(FlatDiagram& diagram, const std::vector<int>& order, Program& program);

}  // namespace blockrun
