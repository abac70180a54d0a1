#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Terminator (in ->), docs/diagram-format.md#48-simulinks-common-blocks: accepts any signal and does nothing. An unconnected output is no
// error, so the block only documents that a signal is deliberately unused; it costs nothing in
// the step loop (no output, no state, not a sink: no phase calls it).
class Terminator final : public Block {
 public:
  static BlockInfo info();
  explicit Terminator(const Params& params);

  void infer_sizes(SizeContext& sizes) override { sizes.input(0); }
};

}  // namespace blockrun::blocks
