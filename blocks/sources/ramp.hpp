#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Ramp (-> out), docs/diagram-format.md#41-sources, element by element:
//   y_i = initial_i                            while t < start_i,
//   y_i = initial_i + slope_i * (t - start_i)  once t >= start_i.
// Scalars are expanded to the largest parameter's size; vectors of different sizes are refused.
class Ramp final : public Block {
 public:
  static BlockInfo info();
  explicit Ramp(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

 private:
  Eigen::VectorXd slope_, start_, initial_;
};

}  // namespace blockrun::blocks
