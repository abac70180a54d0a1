// Shared by the dynamics blocks (ManipulatorDynamics, ForwardDynamics, InverseDynamics,
// ManipulatorEnergy; docs/diagram-format.md#45-robotics): the robot, refused at compile time when
// it carries no inertial parameters, its Dynamics, and the size check of their n x 1 joint inputs.
#pragma once

#include <initializer_list>
#include <memory>
#include <string>

#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/block.hpp"
#include "engine/params.hpp"

namespace blockrun::blocks {

// The block's `robot` (parsed once through robot_cache). Refused, at the parameter, unless some
// joint gives its link a positive mass or a non-zero inertia (docs/diagram-format.md#5-robots): with none, B(q) is
// zero and no dynamics can be computed.
std::shared_ptr<const robot::Robot> dynamics_robot(const Params& params, const std::string& name = "robot");

// The base of the dynamics blocks: the robot of parameter `robot` (dynamics_robot), its
// Dynamics and its joint count n.
class DynamicsBlock : public Block {
 protected:
  explicit DynamicsBlock(const Params& params);
  // Refuses inputs 0, 1, ... (named `inputs`) unless each is n x 1:
  //   "qd is 3x1 but robot 'planar2' has 2 joints".
  void expect_joint_inputs(SizeContext& sizes, std::initializer_list<const char*> inputs) const;

  std::shared_ptr<const robot::Robot> robot_;
  robot::Dynamics dyn_;
  int n_;
};

}  // namespace blockrun::blocks
