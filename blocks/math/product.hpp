#pragma once

#include <Eigen/LU>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Product (in1..inN -> out), docs/diagram-format.md#42-math. `ops` o_1..o_N, one of '*' / '/' per input.
//
// multiplication = elementwise (default):
//   N >= 2: y = u_1 o_1 ... evaluated left to right from 1: y = (1 o_1 u_1) o_2 u_2 ... o_N u_N
//           element by element ('/' divides, so "*/" is u_1 ./ u_2 and "/*" is (1 ./ u_1) .* u_2).
//           The inputs that are not 1x1 must all have one size; a 1x1 beside them is expanded.
//   N == 1: '*': y = prod of u_1's elements; '/': y = 1 / (prod of u_1's elements); y is 1x1.
//   Division by zero follows IEEE (inf or nan), it is not an error.
//
// multiplication = matrix:
//   y = op_1(u_1) * op_2(u_2) * ... * op_N(u_N), op_i(u) = u for '*' and inv(u) for '/'.
//   The sizes must chain (each factor's rows = the previous factor's columns); a '/' input must
//   be square. Inverses are applied by solving with an LU factorisation (partial pivoting)
//   wherever the result is a product, never by forming inv(u) and multiplying:
//     a leading '/' followed by '*':  inv(u_1) * u_2       = solve(u_1, u_2)
//     a '/' after the first factor:   P * inv(u_i), P the product before it, solved from the
//                                     right with u_i's LU (u_i = Pi^-1 L U: W U = P, Z L = W,
//                                     result Z Pi), which is solve(u_i^T, P^T)^T
//   Only a leading '/' followed by another '/', or a single '/' input, forms inv(u_1) itself
//   (as solve(u_1, I)). A single '*' input passes through unchanged.
//   Singular: a '/' input u is singular when its LU factorisation has an exact zero pivot, or
//   when its reciprocal condition number in the 1-norm, rcond = 1 / (||u||_1 * ||inv(u)||_1),
//   is below machine epsilon (2.2e-16): MATLAB's "singular to working precision". It stops the
//   run with an error naming the block, the input, the step and the time. (An input with inf or
//   nan elements is not tested: its result is IEEE's nan/inf.) A cheap lower bound of rcond
//   (Hadamard's inequality, blocks/common/regularity.hpp) settles the clearly regular matrices;
//   below 1e-6 rcond is computed exactly from inv(u), itself from the LU (one more n x n solve).
//   Either way the decision is the exact test's.
//
// All inputs are direct feedthrough. Nothing is allocated per step: every LU, inverse and work
// buffer is sized in infer_sizes.
class Product final : public Block {
 public:
  static BlockInfo info();
  explicit Product(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  struct Divisor {  // work space for one '/' input in matrix mode
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::MatrixXd inverse;
    Eigen::MatrixXd identity;
  };
  void infer_elementwise(SizeContext& sizes);
  void infer_matrix(SizeContext& sizes);
  void output_elementwise();
  void output_matrix(const Step& step);
  void output_fixed_solve(const Step& step);  // fixed_solve_'s case of output_matrix
  // Factorises input i, checks that it is regular (else throws run_failure) and leaves its
  // inverse in divisors_[i].inverse.
  void factorize(int i, const Step& step);
  // Stops the run: input i is singular to working precision.
  [[noreturn]] void singular(int i, const Step& step, bool zero_pivot, double rcond) const;

  std::string ops_;
  std::vector<bool> divide_;  // o_i == '/'
  bool matrix_ = false;
  std::vector<bool> expand_;  // elementwise: input i is a 1x1 expanded to the output's size
  std::vector<Divisor> divisors_;
  std::vector<double> work_a_, work_b_, work_t_;  // matrix mode: ping-pong products, a right solve
  int rows_ = 0;                                 // rows of the running product
  // "/*" of an N x N matrix and an N-vector, N <= 6: a fixed-size solve (y = in1 \ in2, returns rcond).
  double (*fixed_solve_)(const double*, const double*, double*) = nullptr;
};

}  // namespace blockrun::blocks
