// Linear systems, shared by the state-space and transfer-function blocks (discrete here; the
// continuous StateSpace and TransferFunction can read their parameters the same way): the
// matrices A, B, C, D checked for sizes that fit together, and a transfer function's coefficients
// checked and realised in controllable canonical form.
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/params.hpp"

namespace blockrun::blocks {

// x' (or x_{k+1}) = A x + B u,  y = C x + D u;  n states, m inputs, p outputs.
struct StateSpaceMatrices {
  Eigen::MatrixXd A, B, C, D;
  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  // Direct feedthrough: D has a non-zero element.
  bool feedthrough() const { return (D.array() != 0).any(); }
};

// Reads the parameters A (n x n), B (n x m), C (p x n), D (p x m). A matrix left out is zeros of
// the size the others imply: n from A, else B's rows, else C's columns, else 0 (no state); m from
// B's columns, else D's, else 1; p from C's rows, else D's, else 1. Matrices whose sizes do not fit
// are refused at the parameter, naming it, the matrix that set the size, and both sizes.
StateSpaceMatrices state_space_matrices(const Params& params);

// The initial state x_0 from the parameter `name` (a scalar expanded to n elements, or n x 1).
Eigen::VectorXd initial_state(const Params& params, const std::string& name, int n);

// A SISO transfer function b(v)/a(v) in descending powers of v (z or s): both n + 1 long, the
// numerator padded on the left with zeros, a(0) != 0.
struct TransferFunctionCoefficients {
  Eigen::VectorXd b, a;
  int order() const { return static_cast<int>(a.size()) - 1; }
};

// Reads `numerator` and `denominator` (descending powers of `variable`): refuses an empty one, a
// denominator whose first coefficient is 0, and an improper function (the numerator's degree,
// once its leading zeros are dropped, above the denominator's).
TransferFunctionCoefficients transfer_function_coefficients(const Params& params, const std::string& variable);

// The controllable canonical realisation of b/a (normalised by a_0): A the companion matrix with
// first row -a_1..-a_n, ones on the subdiagonal; B = e_1; C_i = b_i - a_i*b_0; D = b_0. Its
// transfer function C (vI - A)^-1 B + D is b/a, in z as in s.
StateSpaceMatrices controllable_canonical(const TransferFunctionCoefficients& tf);

}  // namespace blockrun::blocks
