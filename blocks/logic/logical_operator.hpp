#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// LogicalOperator (in1..inN -> out), docs/diagram-format.md#48-simulinks-common-blocks: AND, OR, NAND, NOR, XOR (an odd number of true
// inputs), NOT (one input); an input counts as true when it is non-zero; y is 1 or 0. N >= 2:
// element by element with 1x1 expansion. N == 1 (other than NOT): over the input's elements, a
// 1x1 output, as Simulink does with one input port.
class LogicalOperator final : public Block {
 public:
  static BlockInfo info();
  explicit LogicalOperator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  enum class Op { And, Or, Nand, Nor, Xor, Not };
  Op op_;
  bool reduce_ = false;      // one input, not NOT: over its elements
  std::vector<int> stride_;  // 0 for an expanded 1x1 input
};

}  // namespace blockrun::blocks
