// The random sources' generator (docs/diagram-format.md#41-sources), engine/counter_random.hpp keyed so that the draw at hit
// j is a pure function of (run seed, block seed, block path, j, element), whatever else the
// diagram holds and whatever order blocks run in.
#pragma once

#include <cstdint>

#include "engine/counter_random.hpp"
#include "engine/params.hpp"

namespace blockrun::blocks::counter_random {

// split, fnv1a, key, word, unit, uniform and normal: engine/counter_random.hpp.
using namespace blockrun::counter_random;

// The random sources' shared parameter `seed` and the sentence their descriptions share.
inline ParamSpec seed_param() {
  return ParamSpec::integer("seed", 0, "the block's seed (a whole number >= 0), combined with the run's seed");
}
// The block's `seed`, refused when negative.
std::uint64_t block_seed(const Params& params);
inline constexpr const char* kStreamText =
    "A new draw at each hit (a discrete block: its period is dt unless it has a sample_time), held between "
    "hits; before its first hit it shows hit 0's draw. Vector parameters give a vector of independent draws; "
    "a scalar applies to every element. The draw at hit j is a pure function of simulation.seed (or --seed), "
    "the block's seed, its path and j (the counter-based generator of docs/semantics.md), so a rerun is "
    "bit-identical and two blocks with the same seed but different names draw independently.";

}  // namespace blockrun::blocks::counter_random
