#pragma once

#include <memory>

#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DirectKinematics (q -> x, T), docs/diagram-format.md#45-robotics:
//   T(q) = base * A_1(q_1) ... A_n(q_n) * tool        (4x4 pose of the end effector)
//   x    = the task coordinates of T, in `task` order: x, y, z = T(0:2, 3);
//          phi = sum_i s_i theta_i over the revolute joints (planar arms and SCARAs only).
// An output nothing reads is not computed; with neither read, the chain is not evaluated.
class DirectKinematics final : public ChainBlock {
 public:
  static BlockInfo info();
  explicit DirectKinematics(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  int m_;  // the task's coordinates
};

}  // namespace blockrun::blocks
