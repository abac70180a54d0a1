// `blockrun linearize` and `blockrun trim` (docs/diagram-format.md#linearization-and-trim): thin
// layers over engine/analysis/linearize.hpp and trim.hpp.
#pragma once

#include "engine/registry.hpp"

namespace blockrun::cli {

// argv[1] is "linearize" or "trim". Exit status 0; trim 1 when the equilibrium was not reached;
// refusals are thrown as Error (exit 2).
int run_control_command(int argc, char** argv, const Registry& registry);

}  // namespace blockrun::cli
