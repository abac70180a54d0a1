#include "blocks/library.hpp"

namespace blockrun {

void add_sink_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
