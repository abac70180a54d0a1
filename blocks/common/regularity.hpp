// The Product block's regularity test of a '/' input (docs/diagram-format.md#42-math: a singular matrix stops the run).
//
// A square A is singular to working precision when its LU factorisation has an exact zero pivot
// or when its reciprocal condition number in the 1-norm,
//     rcond(A) = 1 / (||A||_1 ||inv(A)||_1),
// is below machine epsilon (MATLAB's "singular to working precision").
//
// The exact rcond needs inv(A). Most matrices a diagram divides by are far from singular, and a
// lower bound of rcond that costs no inverse settles them (Hadamard's inequality):
//     inv(A) = adj(A) / det(A), |adj(A)_ij| = |minor_ji| <= prod_{k != i} ||a_k||_2
// (a_k the columns of A), so every column sum of |inv(A)| is at most n P / (m |det A|), with
// P = prod_k ||a_k||_2 and m = min_k ||a_k||_2, and
//     rcond(A) >= |det A| m / (n ||A||_1 P)                                       (*)
// |det A| is the product of the LU's pivots. The bound is used only where it clears
// kClearlyRegular = 1e-6, ten orders of magnitude above eps: the rounding of (*) and of the LU's
// determinant (relative error about kappa * n * eps, kappa = 1 / rcond) cannot carry a matrix
// with rcond near eps that far, so the fast answer is always the exact test's answer. Below
// 1e-6, and where the bound gives no answer (scales that could over- or underflow, below), the
// exact rcond decides.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace blockrun::blocks::regularity {

// The bound (*) above which a matrix is regular without computing its exact rcond.
inline constexpr double kClearlyRegular = 1e-6;

// ||a||_1, the largest column sum of |a_ij|; nan when a has a nan.
template <typename Derived>
double norm1(const Eigen::MatrixBase<Derived>& a) {
  double best = 0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    double s = 0;
    for (Eigen::Index r = 0; r < a.rows(); ++r) s += std::abs(a(r, c));
    if (!(s <= best)) best = s;  // a nan column makes the norm nan
  }
  return best;
}

// The lower bound (*) of rcond(a), a square n x n, norm1_a = ||a||_1, from the diagonal of a's LU
// factorisation (the pivots), or 0 (no answer) where it cannot be trusted: a pivot or a column's
// squared norm outside [2^-E, 2^E], E = 900 / n, or a non-finite ||a||_1. Within those ranges no
// product below over- or underflows, so every operation rounds to within eps of the exact value.
// A zero pivot always gives 0.
template <typename Derived, typename Pivots>
double rcond_lower_bound(const Eigen::MatrixBase<Derived>& a, double norm1_a, const Pivots& pivots) {
  const int n = static_cast<int>(a.cols());
  const int e = 900 / n;
  const double lo = std::ldexp(1.0, -e), hi = std::ldexp(1.0, e);
  if (!(norm1_a >= lo && norm1_a <= hi)) return 0;
  double abs_det = 1;
  double product = 1;  // P^2
  double smallest = hi;  // m^2
  for (int c = 0; c < n; ++c) {
    const double pivot = std::abs(pivots(c)), squared = a.col(c).squaredNorm();
    if (!(pivot >= lo && pivot <= hi && squared >= lo && squared <= hi)) return 0;
    abs_det *= pivot;
    product *= squared;
    if (squared < smallest) smallest = squared;
  }
  return abs_det / (static_cast<double>(n) * norm1_a * std::sqrt(product / smallest));
}

// True where the bound (*) settles that a is regular: rcond(a) >= kClearlyRegular.
template <typename Derived, typename Pivots>
bool clearly_regular(const Eigen::MatrixBase<Derived>& a, double norm1_a, const Pivots& pivots) {
  const double bound = rcond_lower_bound(a, norm1_a, pivots);
  return bound >= kClearlyRegular && bound <= 1;
}

}  // namespace blockrun::blocks::regularity
