// A linear system's matrices, x' = A x + B u (or x_{k+1} = A x_k + B u_k), y = C x + D u, read
// and checked in one place for the state-space and transfer-function blocks.
#pragma once

#include <Eigen/Core>

#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// A SISO transfer function b(v)/a(v) in descending powers of v (z or s), as written: both n + 1
// long, the numerator padded on the left with zeros, a_0 != 0 (not normalised).
struct TransferFunctionCoefficients {
  Eigen::VectorXd b, a;
  int order() const { return static_cast<int>(a.size()) - 1; }

  // Reads `numerator` and `denominator`: refuses an empty or all-zero denominator, one whose first
  // coefficient is 0, and an improper function (the numerator's degree, once its leading zeros are
  // dropped, above the denominator's).
  static TransferFunctionCoefficients from_params(const Params& params, const std::string& variable);
};

struct LinearSystem {
  Eigen::MatrixXd A, B, C, D;
  Eigen::VectorXd initial;  // x_0

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  // y depends on u at the same instant only when D has a non-zero element.
  bool feedthrough() const { return (D.array() != 0).any(); }

  // From `A`, `B`, `C`, `D` (default: zeros) and `initial` (default: zeros): A n x n, B n x m,
  // C p x n, D p x m, initial n x 1 (or a scalar, for every state); a matrix of another size is
  // refused, naming it, its size and the size the others imply.
  static LinearSystem from_state_space(const Params& params);
  // The controllable canonical realisation (MATLAB's tf2ss) of b/a normalised by a_0, SISO, zero
  // initial state: A the companion matrix with first row -a_1..-a_n, ones on the subdiagonal;
  // B = e_1; C_i = b_i - a_i b_0; D = b_0.
  static LinearSystem controllable_canonical(const TransferFunctionCoefficients& tf);
  static LinearSystem from_transfer_function(const Params& params, const std::string& variable) {
    return controllable_canonical(TransferFunctionCoefficients::from_params(params, variable));
  }

  static void add_state_space_params(BlockInfo& info);
  static void add_transfer_function_params(BlockInfo& info, const std::string& variable);
};

}  // namespace blockrun::blocks
