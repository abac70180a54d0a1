#include "blocks/library.hpp"
#include "blocks/sinks/to_workspace.hpp"

namespace blockrun {

void add_sink_blocks(Registry& registry) {
  registry.add<blocks::ToWorkspace>();
}

}  // namespace blockrun
