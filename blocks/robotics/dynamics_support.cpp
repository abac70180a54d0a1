#include "blocks/robotics/dynamics_support.hpp"

#include "blocks/robotics/robot_cache.hpp"

namespace blockrun::blocks {

std::shared_ptr<const robot::Robot> dynamics_robot(const Params& params, const std::string& name) {
  const RobotRef& ref = params.robot(name);
  auto model = robot_model(ref);
  for (const robot::Joint& joint : model->joints)
    if (joint.mass > 0 || !joint.inertia.isZero(0)) return model;
  throw params.error(name,
                     "robot '" + model->name + "' has no inertial parameters: no joint gives its link a mass or an "
                     "inertia, so B(q) would be zero",
                     "give the joints 'mass', 'com' and 'inertia' as docs/diagram-format.md#5-robots describes; "
                     "diagrams/robots/planar2.json is an example");
}

void expect_joint_input(SizeContext& sizes, int port, const std::string& what, const robot::Robot& robot) {
  const Size s = sizes.input(port);
  if (s.rows == robot.dof() && s.cols == 1) return;
  const std::string n = std::to_string(robot.dof());
  throw sizes.input_error(port, what + " is " + s.str() + " but robot '" + robot.name + "' has " + n +
                                    (robot.dof() == 1 ? " joint" : " joints"),
                          "feed a " + n + "x1 column, one value per joint");
}

}  // namespace blockrun::blocks
