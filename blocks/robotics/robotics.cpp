#include "blocks/library.hpp"

namespace blockrun {

void add_robotics_blocks(Registry& /*registry*/) {}

}  // namespace blockrun
