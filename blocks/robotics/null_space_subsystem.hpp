#pragma once

#include <optional>

#include "blocks/robotics/robot/kinematics.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// NullSpaceSubsystem (q, J, Jpinv -> qdot0, w), docs/diagram-format.md#45-robotics:
//   qdot0 = (I - Jpinv J) k0 grad w(q)     (computed as g - Jpinv (J g), g = k0 grad w)
//   joint_limits:   w = -1/(2n) sum_i ((q_i - qbar_i)/(qmax_i - qmin_i))^2,
//                   grad w_i = -(1/n) (q_i - qbar_i)/(qmax_i - qmin_i)^2
//   manipulability: w = sqrt(det(J(q) J(q)^T)) for `task`, its gradient analytic.
// The J and Jpinv inputs are the block's task Jacobian (m x n) and its inverse (n x m).
class NullSpaceSubsystem final : public Block {
 public:
  static BlockInfo info();
  explicit NullSpaceSubsystem(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  robot::Robot robot_;
  robot::NullSpace null_space_;
  int n_;
  std::optional<int> m_;  // the task size J must have; none: any m (joint_limits, no task given)
  int rows_ = 0;          // J's rows, once known
};

}  // namespace blockrun::blocks
