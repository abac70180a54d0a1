#include "blocks/library.hpp"

namespace blockrun {

void add_discrete_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
