#pragma once

#include <memory>

#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// JacobianSubsystem (q -> J, Jpinv), docs/diagram-format.md#45-robotics:
//   J     = the m x n analytic Jacobian of `task` (rows x, y, z: linear velocity; phi: angular
//           velocity about z), or with geometric = true the 6 x n geometric Jacobian
//           [v; w] in the base frame at the end effector;
//   Jpinv = J^+ = V S^+ U^T (singular values below max(m, n) * eps * sigma_max dropped), or with
//           damping lambda > 0 the damped least-squares inverse J^T (J J^T + lambda^2 I)^-1.
// Jpinv (an SVD) is computed only when something reads it.
class JacobianSubsystem final : public ChainBlock {
 public:
  static BlockInfo info();
  explicit JacobianSubsystem(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  bool geometric_;
  int rows_;
  robot::JacobianInverse inverse_;
};

}  // namespace blockrun::blocks
