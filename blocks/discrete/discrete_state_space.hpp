#pragma once

#include "blocks/common/linear_system.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DiscreteStateSpace (u -> y), docs/diagram-format.md#43-discrete:  y_k = C x_k + D u_k,  x_{k+1} = A x_k + B u_k,  x_0 = initial.
// u is m x 1, y is p x 1. Direct feedthrough only when D has a non-zero element; y's size is known
// before u's, so the block can close a feedback loop. Before the first hit y = C x_0.
class DiscreteStateSpace final : public Block {
 public:
  static BlockInfo info();
  explicit DiscreteStateSpace(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  LinearSystem sys_;
  bool feedthrough_ = false;
  Eigen::VectorXd x_, next_;
};

}  // namespace blockrun::blocks
