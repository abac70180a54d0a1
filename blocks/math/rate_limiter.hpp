#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// RateLimiter (in -> out), docs/diagram-format.md#48-simulinks-common-blocks, discrete with state, direct feedthrough. With T the block's
// period, R = rising >= 0, F = falling <= 0 and y_{-1} = initial:
//   y_k = y_{k-1} + min(max(u_k - y_{k-1}, F*T), R*T),   element by element.
// The state is y_{k-1}; `initial` is a scalar (expanded) or of the input's size.
class RateLimiter final : public Block {
 public:
  static BlockInfo info();
  explicit RateLimiter(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  double rising_;
  double falling_;
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd previous_;  // y_{k-1}
};

}  // namespace blockrun::blocks
