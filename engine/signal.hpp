// Signals: every port carries a real matrix of doubles whose size is fixed before the first step
// (docs/diagram-format.md#2-signals). Values live in one arena allocated at compile time; blocks see them through
// Eigen::Map views, so stepping never allocates.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>

namespace blockrun {

struct Size {
  int rows = 0;
  int cols = 0;

  bool operator==(const Size&) const = default;
  bool is_scalar() const { return rows == 1 && cols == 1; }
  int count() const { return rows * cols; }
  std::string str() const { return std::to_string(rows) + "x" + std::to_string(cols); }
  static Size of(const Eigen::MatrixXd& m) { return {static_cast<int>(m.rows()), static_cast<int>(m.cols())}; }
};

using Signal = Eigen::Map<Eigen::MatrixXd>;              // an output, written by its block
using ConstSignal = Eigen::Map<const Eigen::MatrixXd>;   // an input, read-only

// to = from, n values of storage that does not overlap (every port has its own place in the
// arena; a block's state and a log's rows have theirs). In pairs, written out: a plain copy loop
// becomes a call to memmove, which costs more than a few values' copy.
inline void copy_values(const double* __restrict from, Eigen::Index n, double* __restrict to) {
  Eigen::Index i = 0;
  for (; i + 2 <= n; i += 2) {
    const double a = from[i], b = from[i + 1];
    to[i] = a;
    to[i + 1] = b;
  }
  if (i < n) to[i] = from[i];
}

// True when one of x[0 .. n) is inf or NaN, with no branch per value: a value is not finite when
// its exponent's bits are all ones, and exactly then does adding one to the exponent field carry
// into the sign bit; the sums or-ed together (and, add, or on 64-bit lanes: it vectorises) say
// whether any value is.
inline bool any_non_finite(const double* x, std::size_t n) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000, kExponentOne = 0x0010000000000000;
  std::uint64_t carries = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, x + i, sizeof bits);
    carries |= (bits & kExponent) + kExponentOne;
  }
  return carries >> 63;
}

}  // namespace blockrun
