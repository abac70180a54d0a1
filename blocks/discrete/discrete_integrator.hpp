#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DiscreteIntegrator (in -> out), docs/diagram-format.md#43-discrete. T is the block's period, K the gain, clamp(.) holds
// a value inside [lower, upper] (no clamp without limits):
//   x_0 = clamp(initial)                          (the output before the first hit is x_0)
//   forward_euler:  y_k = x_k,                    x_{k+1} = clamp(x_k + K*T*u_k)   (u not feedthrough)
//   backward_euler: y_k = clamp(x_k + K*T*u_k),   x_{k+1} = y_k
//   trapezoidal:    y_k = clamp(x_k + K*T/2*u_k), x_{k+1} = clamp(y_k + K*T/2*u_k)
// Size: a non-scalar `initial` sets the output's size (set before the input's is known, so the
// block can close a feedback loop); a scalar one is expanded to the input's size. The input must
// have the output's size. K, lower and upper are scalars or of the output's size.
class DiscreteIntegrator final : public Block {
 public:
  static BlockInfo info();
  explicit DiscreteIntegrator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  void output_limited();  // backward_euler, trapezoidal with limits
  void update_limited();
  enum class Method { ForwardEuler, BackwardEuler, Trapezoidal };
  Method method_;
  Eigen::MatrixXd initial_, gain_, lower_, upper_;  // as given (limits: -inf / inf when absent)
  bool limited_ = false;
  // Expanded to the output's size in initialize():
  Eigen::MatrixXd x_, lo_, hi_, h_;  // h_ = K*T (forward, backward) or K*T/2 (trapezoidal)
};

}  // namespace blockrun::blocks
