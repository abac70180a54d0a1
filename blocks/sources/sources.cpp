#include "blocks/library.hpp"

namespace blockrun {

void add_source_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
