// Shared support of the robotics blocks: robot models parsed once per robot definition (a small
// process-wide cache), the task parameter, and the q-size check every block makes.
#pragma once

#include <memory>
#include <string>

#include "blocks/robotics/model/kinematics.hpp"
#include "blocks/robotics/model/robot.hpp"
#include "engine/block.hpp"
#include "engine/params.hpp"

namespace blockrun::blocks {

// The robot model of a diagram's robot. Parsed by robot::robot_from_json the first time a
// definition is seen and shared afterwards: the cache is keyed by the RobotRef's name, source and
// definition text, so every block of a compile that names the same robot gets the same model, and
// an edited file is parsed afresh. Refusals (robot, joint, field) are robot_from_json's.
std::shared_ptr<const robot::Robot> robot_model(const RobotRef& ref);

// Registry::set_robot_check: refuses a robot definition that does not make sense.
void check_robot(const RobotRef& ref);

// The block's `task` parameter as a task list; a bad list is refused at the parameter.
robot::Task task_param(const Params& params, const std::string& name = "task");

// Builds Kinematics(robot, task); a refusal (phi on a non-planar arm) is located at `task`.
robot::Kinematics make_kinematics(const Params& params, const robot::Robot& robot, const robot::Task& task);

// Refuses input `port` unless it is n x 1, n the robot's joint count:
//   "q is 3x1 but robot 'scara' has 4 joints".
void expect_joint_vector(SizeContext& sizes, int port, const robot::Robot& robot);

}  // namespace blockrun::blocks
