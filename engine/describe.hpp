// Documentation generated from the same declarations the engine uses: `--list-blocks`,
// `--describe TYPE`, and `--schema` (a JSON Schema of the diagram format with each block type's
// parameters, so an editor validates and completes a diagram while it is typed).
#pragma once

#include <string>

#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun {

std::string list_blocks(const Registry& registry);
std::string describe_block(const BlockInfo& info);
Json diagram_schema(const Registry& registry);

}  // namespace blockrun
