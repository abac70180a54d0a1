#include "blocks/library.hpp"

namespace blockrun {

void add_structure_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
