#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// RelationalOperator (in1, in2 -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = (u1 op u2) ? 1 : 0 element by element, op
// one of == ~= < <= > >=; a 1x1 input beside a larger one is expanded. IEEE comparisons: a NaN
// compares false, except under ~=. Under zero crossing (docs/diagram-format.md#events) it watches
// u1 - u2 element by element and keeps its output, 0 or 1, as the mode: inside an integration the
// output is the one its last major time left.
class RelationalOperator final : public Block {
 public:
  static BlockInfo info();
  explicit RelationalOperator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return static_cast<int>(holds_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  enum class Op { Equal, NotEqual, Less, LessEqual, Greater, GreaterEqual };
  template <class Compare>
  void apply(Compare compare);
  template <class Compare>
  bool set_modes(Compare compare, bool at_event);
  Op op_;
  int stride_[2] = {1, 1};
  std::vector<char> holds_;  // under zero crossing: each element's output as the last major time left it
  std::vector<signed char> zero_side_;  // per element: past_zero's side (blocks/common/zero_crossings.hpp)
};

}  // namespace blockrun::blocks
