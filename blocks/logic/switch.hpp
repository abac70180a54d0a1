#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Switch (in1, in2, in3 -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = in1 where the control in2 passes the criterion,
// else in3, element by element; a 1x1 input beside larger ones is expanded. Criteria:
// `u2 >= threshold` (default), `u2 > threshold`, `u2 ~= 0`. Direct feedthrough on all three.
class Switch final : public Block {
 public:
  static BlockInfo info();
  explicit Switch(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  enum class Criterion { AtLeast, Above, NonZero };
  Criterion criterion_;
  double threshold_;
  int stride_[3] = {1, 1, 1};  // 0 for an expanded 1x1 input
};

}  // namespace blockrun::blocks
