// The counter-based generator behind every random draw (docs/semantics.md, "Random sources"): a
// draw is a pure function of a key, a counter and an element, so it does not depend on what else
// runs or in which order. The random sources (docs/diagram-format.md#41-sources) key it by the run's seed, the block's seed
// and path; a sweep (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram) by the sweep's seed and the case number. A change here changes every
// stream, so the tests pin the first draws to golden values.
#pragma once

#include <cstdint>
#include <string_view>

namespace blockrun::counter_random {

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

// A stream's key: split(split(split(seed) ^ sub_seed) ^ fnv1a(name)).
constexpr std::uint64_t key(std::uint64_t seed, std::uint64_t sub_seed, std::string_view name) {
  return split(split(split(seed) ^ sub_seed) ^ fnv1a(name));
}

// The 64-bit word of draw i at counter j: split(split(key ^ j) ^ i).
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

}  // namespace blockrun::counter_random
