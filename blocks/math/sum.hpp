#pragma once

#include <utility>

#include "engine/block.hpp"
#include "engine/registry.hpp"
#include "engine/small_vector.hpp"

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
  StepFunction output_function() const override { return few_inputs_sum_; }

 private:
  void output_general();  // every case but two or three inputs of one size
  // y = ((+-u1) +- u2) +- u3 by Negative's bits, N elements (0: count_).
  template <int Inputs, unsigned Negative, int N>
  static void few_inputs_sum(Block& sum, const Step&);
  template <int Inputs, unsigned... Negatives>
  static StepFunction few_inputs_sum_for(unsigned negative, Eigen::Index count,
                                         std::integer_sequence<unsigned, Negatives...>);
  // Per input (up to four in place, no allocation for the usual Sum):
  SmallVector<char, 4> negative_;  // s_i == '-'
  SmallVector<char, 4> expand_;    // input i is a 1x1 added to every element of a larger output
  // Two or three inputs of the output's size: their signed sum, a loop over the output's count_
  // elements (null: any other case); decided with the sizes.
  StepFunction few_inputs_sum_ = nullptr;
  Eigen::Index count_ = 0;
};

}  // namespace blockrun::blocks
