#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Integrator (in -> out), continuous (docs/diagram-format.md#47-continuous): x' = u, y = x, x(t_start)
// = initial. With limits: x_0 must lie inside them; a component on a limit with u pushing
// outwards has x' = 0; after each step of the solver the state is clamped into the limits.
// Not direct feedthrough, so it breaks algebraic loops. Size: as DiscreteIntegrator's.
class Integrator final : public Block {
 public:
  static BlockInfo info();
  explicit Integrator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  int continuous_state_size() const override { return static_cast<int>(output_size(0).count()); }
  void initialize() override;
  void output(const Step& step) override;
  void derivatives(const Step& step) override;
  bool project_state() override;

 private:
  Eigen::MatrixXd initial_, lower_, upper_;  // as given (limits: -inf / inf when absent)
  bool limited_ = false;
  Eigen::VectorXd lo_, hi_;  // expanded to the state's size in initialize()
};

}  // namespace blockrun::blocks
