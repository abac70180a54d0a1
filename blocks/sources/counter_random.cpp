#include "blocks/sources/counter_random.hpp"

namespace blockrun::blocks::counter_random {

std::uint64_t block_seed(const Params& params) {
  const long seed = params.integer("seed");
  if (seed < 0)
    throw params.error("seed", "must be a whole number >= 0, found " + std::to_string(seed),
                       "did you mean " + std::to_string(-seed) + "?");
  return static_cast<std::uint64_t>(seed);
}

}  // namespace blockrun::blocks::counter_random
