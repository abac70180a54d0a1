#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// RelationalOperator (in1, in2 -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = (u1 op u2) ? 1 : 0 element by element, op
// one of == ~= < <= > >=; a 1x1 input beside a larger one is expanded. IEEE comparisons: a NaN
// compares false, except under ~=.
class RelationalOperator final : public Block {
 public:
  static BlockInfo info();
  explicit RelationalOperator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  enum class Op { Equal, NotEqual, Less, LessEqual, Greater, GreaterEqual };
  template <class Compare>
  void apply(Compare compare);
  Op op_;
  int stride_[2] = {1, 1};
};

}  // namespace blockrun::blocks
