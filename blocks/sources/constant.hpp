#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Constant (-> out), docs/diagram-format.md#41-sources:  y_k = value  (a scalar, a vector or a matrix).
class Constant final : public Block {
 public:
  static BlockInfo info();
  explicit Constant(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  Eigen::MatrixXd value_;
};

}  // namespace blockrun::blocks
