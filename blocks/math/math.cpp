#include "blocks/library.hpp"
#include "blocks/math/gain.hpp"
#include "blocks/math/product.hpp"
#include "blocks/math/sum.hpp"

namespace blockrun {

// The math family, spec 4.2, in the spec's order.
void add_math_blocks(Registry& registry) {
  registry.add<blocks::Sum>();
  registry.add<blocks::Gain>();
  registry.add<blocks::Product>();
}

}  // namespace blockrun
