#include "blocks/math/math.hpp"
#include "blocks/math/dead_zone.hpp"
#include "blocks/math/demux.hpp"
#include "blocks/math/fcn.hpp"
#include "blocks/math/gain.hpp"
#include "blocks/math/math_function.hpp"
#include "blocks/math/min_max.hpp"
#include "blocks/math/mux.hpp"
#include "blocks/math/product.hpp"
#include "blocks/math/quantizer.hpp"
#include "blocks/math/rate_limiter.hpp"
#include "blocks/math/relay.hpp"
#include "blocks/math/saturation.hpp"
#include "blocks/math/selector.hpp"
#include "blocks/math/sum.hpp"
#include "blocks/math/transpose.hpp"

namespace blockrun {

// The math family, docs/diagram-format.md#42-math, in the format's order.
void add_math_blocks(Registry& registry) {
  registry.add<blocks::Sum>();
  registry.add<blocks::Gain>();
  registry.add<blocks::Product>();
  registry.add<blocks::Transpose>();
  registry.add<blocks::Mux>();
  registry.add<blocks::Demux>();
  registry.add<blocks::Selector>();
  registry.add<blocks::Saturation>();
  registry.add<blocks::MathFunction>();
  // the common blocks' (docs/diagram-format.md#48-simulinks-common-blocks) math and discontinuity blocks.
  registry.add<blocks::MinMax>();
  registry.add<blocks::DeadZone>();
  registry.add<blocks::Quantizer>();
  registry.add<blocks::RateLimiter>();
  registry.add<blocks::Relay>();
  registry.add<blocks::Fcn>();
}

}  // namespace blockrun
