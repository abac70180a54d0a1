// Element-by-element loops for the small signals most ports carry (one to a few elements), over
// a block's own storage and the arena's ports, which never overlap (every port has its own
// place): declared so (restrict) the compiler tests no overlap and calls no library function,
// with the same operation on each element as the Eigen expression it replaces.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "engine/signal.hpp"

namespace blockrun::blocks {

// to = from (engine/signal.hpp's copy_values).
inline void copy_elements(const double* __restrict from, Eigen::Index n, double* __restrict to) {
  copy_values(from, n, to);
}

// y = k u.
inline void scale_elements(double k, const double* __restrict u, Eigen::Index n, double* __restrict y) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = k * u[i];
}

// The same loops with the element count known to the compiler: for N > 0 its N elements written
// out (no count tested at run time, no remainder; pairs in SIMD registers), for N = 0 the loop
// over the count n. The same operation on each element, so the same results, whichever runs.
template <int N>
inline void copy_elements_of(const double* __restrict from, Eigen::Index n, double* __restrict to) {
  copy_elements(from, N > 0 ? N : n, to);  // in pairs: GCC makes a memcpy call of a plain loop
}

template <int N>
inline void scale_elements_of(double k, const double* __restrict u, Eigen::Index n, double* __restrict y) {
  if constexpr (N == 0)
    scale_elements(k, u, n, y);
  else
    for (int i = 0; i < N; ++i) y[i] = k * u[i];
}

// f(std::integral_constant<int, N>{}), inline, with N = n for the counts most signals have, 1 (a
// scalar), 4 (a SCARA's joints, a quaternion) and 2 (a two-link arm's joints), and N = 0 (the
// loop over n) for any other: at most three tests of a count fixed with the sizes, which the
// branch predictor learns, and no call.
template <typename F>
[[gnu::always_inline]] inline void for_count(Eigen::Index n, F&& f) {
  if (n == 1)
    f(std::integral_constant<int, 1>{});
  else if (n == 4)
    f(std::integral_constant<int, 4>{});
  else if (n == 2)
    f(std::integral_constant<int, 2>{});
  else
    f(std::integral_constant<int, 0>{});
}

// What choose(std::integral_constant<int, N>{}) returns, with N = n for the counts a block's step
// function is written out for (1, 2: a planar arm's joints, 4), and N = 0 (the loop over n) for
// any other: for Block::output_function, chosen once with the sizes, so a third count costs
// nothing at run time.
template <typename Choose>
auto chosen_for_count(Eigen::Index n, Choose&& choose) {
  return n == 1   ? choose(std::integral_constant<int, 1>{})
         : n == 2 ? choose(std::integral_constant<int, 2>{})
         : n == 4 ? choose(std::integral_constant<int, 4>{})
                  : choose(std::integral_constant<int, 0>{});
}

// y = x + h .* u.
inline void add_scaled_elements(const double* __restrict x, const double* __restrict h, const double* __restrict u,
                                Eigen::Index n, double* __restrict y) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = x[i] + h[i] * u[i];
}

// x = x + h .* u, in place.
inline void add_scaled_elements_in_place(const double* __restrict h, const double* __restrict u, Eigen::Index n,
                                         double* __restrict x) {
  for (Eigen::Index i = 0; i < n; ++i) x[i] = x[i] + h[i] * u[i];
}

// y = a + w (b - a): a point on the line through a and b.
inline void interpolate_elements(const double* __restrict a, const double* __restrict b, double w, Eigen::Index n,
                                 double* __restrict y) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = a[i] + w * (b[i] - a[i]);
}

}  // namespace blockrun::blocks
