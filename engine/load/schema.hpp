// `--schema`: a JSON Schema of the diagram format with each block type's parameters, made from
// the same declarations the loader checks, so an editor validates and completes a diagram while
// it is typed.
#pragma once

#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun {

Json diagram_schema(const Registry& registry);

}  // namespace blockrun
