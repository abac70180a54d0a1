#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// MinMax (in1..inN -> out), docs/diagram-format.md#48-simulinks-common-blocks: `function` min or max. One input: over its elements, a 1x1
// output; N >= 2: element by element, a 1x1 input expanded beside larger ones. A NaN among the
// operands gives NaN (it is never silently skipped).
// Under zero crossing (docs/diagram-format.md#events) each output element keeps which operand is
// the extreme (its mode) and watches y - u_i, the current extreme minus each operand (the
// extreme's own function is 0): inside an integration y is the kept operand, even where another
// has passed it since.
class MinMax final : public Block {
 public:
  static BlockInfo info();
  explicit MinMax(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return static_cast<int>(extreme_.size()) * operands_; }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  // Operand i of output element e: element i of the one input, or input i's element e.
  double operand(int i, Eigen::Index e) const {
    return input_count() == 1 ? in(0).data()[i] : in(i).data()[e * stride_[i]];
  }
  bool max_;
  std::vector<int> stride_;
  // Under zero crossing: the operands per output element (at least 2, else none is watched), and
  // per output element the extreme's operand as the last major time left it.
  int operands_ = 0;
  std::vector<int> extreme_;
  std::vector<signed char> zero_side_;  // per function: past_zero's side (blocks/common/zero_crossings.hpp)
};

}  // namespace blockrun::blocks
