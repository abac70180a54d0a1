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
