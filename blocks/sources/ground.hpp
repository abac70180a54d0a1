#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Ground (-> out), docs/diagram-format.md#48-simulinks-common-blocks: zeros of `size` [rows, cols] (default [1, 1]).
class Ground final : public Block {
 public:
  static BlockInfo info();
  explicit Ground(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override {}  // the output is zero from `initialize` on

 private:
  Size size_;
};

}  // namespace blockrun::blocks
