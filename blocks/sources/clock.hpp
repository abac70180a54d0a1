#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Clock (-> out), docs/diagram-format.md#41-sources:  y_k = t_k = t_start + k*dt (as the engine computes it from k).
class Clock final : public Block {
 public:
  static BlockInfo info();
  explicit Clock(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;
};

}  // namespace blockrun::blocks
