#include "engine/counter_random.hpp"

#include <cmath>

namespace blockrun::counter_random {

double uniform(std::uint64_t key, std::uint64_t j, std::uint64_t element, double lo, double hi) {
  const double y = lo + (hi - lo) * unit(key, j, element);
  return y < hi ? y : std::nextafter(hi, lo);
}

double normal(std::uint64_t key, std::uint64_t j, std::uint64_t element) {
  const double u1 = unit(key, j, 2 * element);
  const double u2 = unit(key, j, 2 * element + 1);
  constexpr double two_pi = 6.283185307179586;  // 2*pi rounded to double
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(two_pi * u2);
}

}  // namespace blockrun::counter_random
