#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Sine (-> out), docs/diagram-format.md#41-sources, element by element:
//   y_i = bias_i + amplitude_i * sin(frequency_i * t + phase_i)   (frequency in rad/s)
// Scalars are expanded to the largest parameter's size; vectors of different sizes are refused.
class Sine final : public Block {
 public:
  static BlockInfo info();
  explicit Sine(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

 private:
  Eigen::VectorXd amplitude_, frequency_, phase_, bias_;
};

}  // namespace blockrun::blocks
