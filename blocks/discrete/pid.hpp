#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// PID (e -> u), spec 4.8, the discrete form (a `sample_time`, or a discrete-only diagram: every
// diagram the engine runs today), with T the block's period, element by element on e:
//   u_raw,k = P e_k + I x_k + D N (e_k - z_k),   u_k = min(max(u_raw,k, lower), upper)
//   x_{k+1} = x_k + T e_k   (held, x_{k+1} = x_k, while u_raw is outside the limits and I*e_k
//                            drives it further out: clamping anti-windup)
//   z_{k+1} = z_k + T N (e_k - z_k)
// x is the integrator's state (x_0 = initial), z the derivative filter's (z_0 = filter_initial).
// Direct feedthrough. The continuous form (x' = e, z' = N (e - z)) is the same output equation
// with these two updates replaced by derivatives; it belongs to the continuous-time engine.
class PID final : public Block {
 public:
  static BlockInfo info();
  explicit PID(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;

 private:
  double raw(Eigen::Index e, double error) const {
    return p_ * error + i_ * x_.data()[e] + d_ * n_ * (error - z_.data()[e]);
  }
  double p_, i_, d_, n_;
  double lower_, upper_;
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd filter_initial_;
  Eigen::MatrixXd x_;  // the integrator's state
  Eigen::MatrixXd z_;  // the derivative filter's state
};

}  // namespace blockrun::blocks
