// The Product block's regularity test of a '/' input (spec 4.2: a singular matrix stops the run).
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
// 1e-6 (and for a non-finite bound: overflow, underflow) the exact rcond decides.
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

// The lower bound (*) of rcond(a): a is square, norm1_a = ||a||_1 and abs_det = |det a|.
// Not finite (or 0) when the column norms overflow or underflow: then it says nothing.
template <typename Derived>
double rcond_lower_bound(const Eigen::MatrixBase<Derived>& a, double norm1_a, double abs_det) {
  double product = 1;  // P^2
  double smallest = std::numeric_limits<double>::infinity();  // m^2
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    const double squared = a.col(c).squaredNorm();
    product *= squared;
    if (squared < smallest) smallest = squared;
  }
  return abs_det / (static_cast<double>(a.cols()) * norm1_a * std::sqrt(product / smallest));
}

}  // namespace blockrun::blocks::regularity
