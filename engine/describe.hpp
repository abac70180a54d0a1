// Documentation generated from the same declarations the engine uses: `--list-blocks` and
// `--describe TYPE` (engine/load/schema.hpp makes `--schema` from them too).
#pragma once

#include <string>

#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun {

std::string list_blocks(const Registry& registry);
std::string describe_block(const BlockInfo& info);

}  // namespace blockrun
