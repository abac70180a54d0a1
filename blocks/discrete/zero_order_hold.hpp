#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// ZeroOrderHold (in -> out), docs/diagram-format.md#43-discrete: y = u at each hit, held between hits. A discrete block (it
// declares state, so under a continuous solver it keeps its period: dt unless it has a
// sample_time): it samples a continuous signal. Direct feedthrough; zeros before the first hit.
class ZeroOrderHold final : public Block {
 public:
  static BlockInfo info();
  explicit ZeroOrderHold(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;
};

}  // namespace blockrun::blocks
