#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DeadZone (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = 0 for start <= u <= end, u - end above, u - start below,
// element by element; start <= end.
class DeadZone final : public Block {
 public:
  static BlockInfo info();
  explicit DeadZone(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  double start_;
  double end_;
};

}  // namespace blockrun::blocks
