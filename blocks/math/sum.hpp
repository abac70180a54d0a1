#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Sum (in1..inN -> out), docs/diagram-format.md#42-math. `signs` s_1..s_N, one of '+' / '-' per input:
//   N >= 2: y = s_1*u_1 + s_2*u_2 + ... + s_N*u_N, element by element. The inputs that are
//           not 1x1 must all have one size, which is the output's; a 1x1 input beside them is
//           expanded (added to every element). All inputs 1x1: y is 1x1.
//   N == 1: y = s_1 * (sum of u_1's elements), a 1x1 output (Simulink's single-input Sum);
//           the elements are added one by one in column-major order.
// Evaluated left to right: y = s_1*u_1, then y += s_i*u_i for i = 2..N. All inputs are direct
// feedthrough.
class Sum final : public Block {
 public:
  static BlockInfo info();
  explicit Sum(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  void output_general();  // every case but a pair and three inputs of one size
  std::vector<char> negative_;  // s_i == '-'
  std::vector<char> expand_;  // input i is a 1x1 added to every element of a larger output
  // Two inputs of the output's size: y = (+-a) + (+-b) by their signs, a loop over the output's
  // count_ elements (null: any other case); both decided with the sizes.
  void (*pair_sum_)(const double* a, const double* b, Eigen::Index n, double* y) = nullptr;
  Eigen::Index count_ = 0;
  // Three inputs of the output's size: y = ((+-u0) + (+-u1)) + (+-u2) by their signs, over count_
  // elements (null: any other case), decided with the sizes.
  void (*triple_sum_)(const double* const* u, Eigen::Index n, double* y) = nullptr;
};

}  // namespace blockrun::blocks
