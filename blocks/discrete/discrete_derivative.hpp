#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DiscreteDerivative (in -> out), docs/diagram-format.md#43-discrete, T the block's period and K its `gain`:
//   y_k = K (u_k - u_{k-1}) / T,  with u_{-1} = `initial` when it is given (Simulink's previous
//   input; 0 gives y_0 = K u_0 / T), else u_{-1} = u_0, so the first hit outputs y_0 = 0.
// Direct feedthrough, with state: the previous input.
class DiscreteDerivative final : public Block {
 public:
  static BlockInfo info();
  explicit DiscreteDerivative(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  double gain_ = 1;              // K
  bool has_initial_ = false;     // `initial` given: u_{-1} = initial_
  Eigen::MatrixXd initial_;      // u_{-1} as written (1x1: every element)
  Eigen::MatrixXd previous_;     // u_{k-1}
  bool first_ = true;            // no hit yet and no `initial`: u_{-1} = u_0
  double period_ = 0;            // T
};

}  // namespace blockrun::blocks
