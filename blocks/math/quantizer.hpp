#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Quantizer (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = q * round(u / q), halves away from zero (std::round), q > 0.
class Quantizer final : public Block {
 public:
  static BlockInfo info();
  explicit Quantizer(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  double q_;
};

}  // namespace blockrun::blocks
