#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// UnitDelay (in -> out), docs/diagram-format.md#43-discrete:  x_0 = initial,  y_k = x_k,  x_{k+1} = u_k  (u not feedthrough).
// Size as DiscreteIntegrator's: a non-scalar `initial` sets the output's size before the input's
// is known (so the block can close a feedback loop); a scalar one is expanded to the input's size.
class UnitDelay final : public Block {
 public:
  static BlockInfo info();
  explicit UnitDelay(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  StepFunction output_function() const override;  // for the count of elements
  StepFunction update_function() const override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  template <int N>
  static void output_of(Block& delay, const Step&);  // y = x, N elements (0: x's count)
  template <int N>
  static void update_of(Block& delay, const Step&);  // x = u
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd x_;
};

}  // namespace blockrun::blocks
