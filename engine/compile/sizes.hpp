// The sizes pass (docs/diagram-format.md#2-signals): every output's rows x cols, from the sources and parameters
// through each block's `infer_sizes`, driven by the graph.
//
// A block is asked once all its inputs' sizes are known (a worklist: each link is followed once).
// When nothing is ready but blocks remain, they wait on each other around a loop, which a block
// with state and no feedthrough input cuts: first each waiting block with state is asked once
// with its inputs still unknown (a UnitDelay with a vector `initial` says its output's size
// then); if that settles nothing, the first such block of the listing is assumed to output a
// scalar (Simulink's default). If its input turns out larger, the assumption is revised to that
// size and the pass starts again with it.
#pragma once

#include <vector>

#include "engine/compile/flat_diagram.hpp"

namespace blockrun {

// Fills every block's output_sizes; refuses mismatches (naming both blocks, ports and sizes) and
// loops whose sizes cannot be worked out (naming their blocks).
// loop_cut_sources: the blocks that feed a solved algebraic loop's cut inputs (loops.hpp), whose
// outputs may be assumed as a UnitDelay's are.
void infer_sizes(FlatDiagram& diagram, const std::vector<int>& loop_cut_sources = {});

}  // namespace blockrun
