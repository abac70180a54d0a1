#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Transpose (in -> out), docs/diagram-format.md#42-math: y = u^T; an r x c input gives a c x r output (a column
// vector becomes a row). Direct feedthrough.
class Transpose final : public Block {
 public:
  static BlockInfo info();
  explicit Transpose(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
};

}  // namespace blockrun::blocks
