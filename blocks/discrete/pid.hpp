#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// PID (e -> u), docs/diagram-format.md#48-simulinks-common-blocks, element by element on e, in one of two forms:
// - discrete (a `sample_time`, or the solver `discrete`), T the block's period:
//     u_raw,k = P e_k + I x_k + D N (e_k - z_k),   u_k = min(max(u_raw,k, lower), upper)
//     x_{k+1} = x_k + T e_k   (held, x_{k+1} = x_k, while u_raw is outside the limits and I*e_k
//                              drives it further out: clamping anti-windup)
//     z_{k+1} = z_k + T N (e_k - z_k)
// - continuous (no sample_time under a continuous solver): the same output equation at every
//   time the solver asks, with continuous state [x; z] (2 values per element of e):
//     x' = e (0 while clamped, as above),   z' = N (e - z)
// x is the integrator's state (x_0 = initial), z the derivative filter's (z_0 = filter_initial).
// Direct feedthrough.
class PID final : public Block {
 public:
  static BlockInfo info();
  explicit PID(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;
  int continuous_state_size() const override { return continuous_rate() ? 2 * count_ : 0; }
  void derivatives(const Step&) override;

 private:
  double raw(int e, double error) const { return p_ * error + i_ * x_[e] + d_ * n_ * (error - z_[e]); }
  // Clamping: the integrator holds while u_raw is outside the limits and I*e pushes it further.
  bool clamped(int e, double error) const {
    const double u_raw = raw(e, error);
    const double push = i_ * error;
    return (u_raw > upper_ && push > 0) || (u_raw < lower_ && push < 0);
  }
  double p_, i_, d_, n_;
  double lower_, upper_;
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd filter_initial_;
  int count_ = 0;           // e's elements
  Eigen::MatrixXd states_;  // the discrete form's x and z, one column each
  double* x_ = nullptr;     // the integrator's state: in states_, or the continuous state
  double* z_ = nullptr;     // the derivative filter's state, beside it
};

}  // namespace blockrun::blocks
