#include "blocks/library.hpp"
#include "blocks/math/gain.hpp"

namespace blockrun {

void add_math_blocks(Registry& registry) {
  registry.add<blocks::Gain>();
}

}  // namespace blockrun
