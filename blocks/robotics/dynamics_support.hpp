// Shared by the dynamics blocks (ManipulatorDynamics, ForwardDynamics, InverseDynamics, spec
// 4.5): the robot, refused at compile time when it carries no inertial parameters, and the size
// check of their n x 1 joint inputs.
#pragma once

#include <memory>
#include <string>

#include "blocks/robotics/robot/robot.hpp"
#include "engine/block.hpp"
#include "engine/params.hpp"

namespace blockrun::blocks {

// The block's `robot` (parsed once through robot_cache). Refused, at the parameter, unless some
// joint gives its link a positive mass or a non-zero inertia (spec section 5): with none, B(q) is
// zero and no dynamics can be computed.
std::shared_ptr<const robot::Robot> dynamics_robot(const Params& params, const std::string& name = "robot");

// Refuses input `port` unless it is n x 1, n the robot's joint count:
//   "qd is 3x1 but robot 'planar2' has 2 joints".
void expect_joint_input(SizeContext& sizes, int port, const std::string& what, const robot::Robot& robot);

}  // namespace blockrun::blocks
