#pragma once

#include "blocks/robotics/robot/kinematics.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Manipulability (q -> w), docs/diagram-format.md#45-robotics: w = sqrt(det(J(q) J(q)^T)), J the m x n task Jacobian
// (Yoshikawa's measure; 0 at a singularity).
class Manipulability final : public Block {
 public:
  static BlockInfo info();
  explicit Manipulability(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  robot::Kinematics kin_;
  int n_;
};

}  // namespace blockrun::blocks
