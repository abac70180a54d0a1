#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// MinMax (in1..inN -> out), docs/diagram-format.md#48-simulinks-common-blocks: `function` min or max. One input: over its elements, a 1x1
// output; N >= 2: element by element, a 1x1 input expanded beside larger ones. A NaN among the
// operands gives NaN (it is never silently skipped).
class MinMax final : public Block {
 public:
  static BlockInfo info();
  explicit MinMax(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  bool max_;
  std::vector<int> stride_;
};

}  // namespace blockrun::blocks
