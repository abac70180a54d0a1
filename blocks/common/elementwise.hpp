// Element-by-element loops for the small signals most ports carry (one to a few elements), over
// a block's own storage and the arena's ports, which never overlap (every port has its own
// place): declared so (restrict) the compiler tests no overlap and calls no library function,
// with the same operation on each element as the Eigen expression it replaces.
#pragma once

#include <Eigen/Core>

namespace blockrun::blocks {

// to = from. In pairs, written out: a plain copy loop becomes a call to memmove.
inline void copy_elements(const double* __restrict from, Eigen::Index n, double* __restrict to) {
  Eigen::Index i = 0;
  for (; i + 2 <= n; i += 2) {
    const double a = from[i], b = from[i + 1];
    to[i] = a;
    to[i + 1] = b;
  }
  if (i < n) to[i] = from[i];
}

// y = k u.
inline void scale_elements(double k, const double* __restrict u, Eigen::Index n, double* __restrict y) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = k * u[i];
}

// The same loops with the element count known when the block's sizes are: `Kernel<N>::run` for
// N > 0 has the loop's N elements written out by the compiler (no count tested at run time, no
// remainder; pairs in SIMD registers), Kernel<0>::run the general loop over the count it is given.
// A block picks one with kernel_for_count once, with the sizes, and calls it through the pointer:
// the same operation on each element, so the same results, whichever runs.
template <int N>
struct CopyElements {
  static void run(const double* __restrict from, Eigen::Index n, double* __restrict to) {
    if constexpr (N == 0)
      copy_elements(from, n, to);
    else
      for (int i = 0; i < N; ++i) to[i] = from[i];
  }
};

template <int N>
struct ScaleElements {
  static void run(double k, const double* __restrict u, Eigen::Index n, double* __restrict y) {
    if constexpr (N == 0)
      scale_elements(k, u, n, y);
    else
      for (int i = 0; i < N; ++i) y[i] = k * u[i];
  }
};

// Kernel<n>::run for the small counts most signals have (a scalar, a point in 2-D or 3-D, a
// SCARA's or a 6-joint arm's joints), Kernel<0>::run for any other.
template <template <int> class Kernel>
constexpr decltype(&Kernel<0>::run) kernel_for_count(Eigen::Index n) {
  switch (n) {
    case 1: return &Kernel<1>::run;
    case 2: return &Kernel<2>::run;
    case 3: return &Kernel<3>::run;
    case 4: return &Kernel<4>::run;
    case 6: return &Kernel<6>::run;
    default: return &Kernel<0>::run;
  }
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
