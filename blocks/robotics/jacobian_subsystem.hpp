#pragma once

#include <memory>

#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// JacobianSubsystem (q -> J, Jpinv), spec 4.5:
//   J     = the m x n analytic Jacobian of `task` (rows x, y, z: linear velocity; phi: angular
//           velocity about z), or with geometric = true the 6 x n geometric Jacobian
//           [v; w] in the base frame at the end effector;
//   Jpinv = J^+ = V S^+ U^T (singular values below max(m, n) * eps * sigma_max dropped), or with
//           damping lambda > 0 the damped least-squares inverse J^T (J J^T + lambda^2 I)^-1.
// Jpinv (an SVD) is computed only when something reads it.
class JacobianSubsystem final : public Block {
 public:
  static BlockInfo info();
  explicit JacobianSubsystem(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;

 private:
  std::shared_ptr<const robot::Robot> model_;
  robot::Kinematics kin_;                // the block's own (checks at construction)
  std::shared_ptr<SharedChain> chain_;   // shared with blocks of the same robot, task and q
  bool geometric_;
  int n_;
  int rows_;
  robot::JacobianInverse inverse_;
};

}  // namespace blockrun::blocks
