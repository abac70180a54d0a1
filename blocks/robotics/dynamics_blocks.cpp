#include "blocks/library.hpp"

namespace blockrun {

void add_dynamics_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
