// The random sources' generator (spec 4.1): counter-based, so the draw at hit j is a pure function
// of (run seed, block seed, block path, j, element), whatever else the diagram holds and whatever
// order blocks run in. The algorithm is written down in docs/semantics.md ("Random sources"); a
// change here changes every stream, so the tests pin the first draws to golden values.
#pragma once

#include <cstdint>
#include <string_view>

#include "engine/params.hpp"

namespace blockrun::blocks::counter_random {

// SplitMix64's output function on the state x + gamma (one SplitMix64 step from state x).
constexpr std::uint64_t split(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// 64-bit FNV-1a of the bytes of `text`.
constexpr std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// The block's key: split(split(split(run_seed) ^ block_seed) ^ fnv1a(path)).
constexpr std::uint64_t key(std::uint64_t run_seed, std::uint64_t block_seed, std::string_view path) {
  return split(split(split(run_seed) ^ block_seed) ^ fnv1a(path));
}

// The 64-bit word of draw i at hit j: split(split(key ^ j) ^ i).
constexpr std::uint64_t word(std::uint64_t key, std::uint64_t j, std::uint64_t i) { return split(split(key ^ j) ^ i); }

// A uniform double on [0, 1): the word's top 53 bits times 2^-53.
constexpr double unit(std::uint64_t key, std::uint64_t j, std::uint64_t i) {
  return static_cast<double>(word(key, j, i) >> 11) * 0x1.0p-53;
}

// Uniform on [lo, hi) (lo < hi): lo + (hi - lo)*unit, and the largest double below hi if rounding
// reached hi.
double uniform(std::uint64_t key, std::uint64_t j, std::uint64_t element, double lo, double hi);

// Standard normal by Box-Muller from draws 2e and 2e+1: sqrt(-2 ln(1 - u1)) * cos(2 pi u2).
double normal(std::uint64_t key, std::uint64_t j, std::uint64_t element);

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
