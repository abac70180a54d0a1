#include "blocks/robotics/manipulability.hpp"

#include "blocks/robotics/robot_cache.hpp"

namespace blockrun::blocks {

BlockInfo Manipulability::info() {
  return BlockInfo("Manipulability", "robotics",
                   "Yoshikawa's manipulability w = sqrt(det(J(q) J(q)^T)) of the m x n task Jacobian J of "
                   "`task` (as JacobianSubsystem's J): the volume of the velocity ellipsoid, 0 at a singularity. "
                   "Choose the task the arm can actually move in (a planar arm: [\"x\", \"y\"] or "
                   "[\"x\", \"y\", \"phi\"]; with z its J has a zero row and w is 0).")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`)"))
      .param(ParamSpec::strings("task", Json::array({"x", "y", "z"}),
                                "the task coordinates, from x, y, z, phi, roll, pitch, yaw"))
      .input("q", "the joint values, n x 1")
      .output("w", "the manipulability, 1x1");
}

Manipulability::Manipulability(const Params& params)
    : Block(params),
      kin_(make_kinematics(params, *cached_robot(params.definition("robot")), task_param(params))),
      n_(kin_.dof()) {
  add_input("q", /*feedthrough=*/true);
  add_output("w");
}

void Manipulability::infer_sizes(SizeContext& sizes) {
  expect_joint_vector(sizes, 0, kin_.robot());
  sizes.set_output(0, {1, 1});
}

void Manipulability::output(const Step&) {
  kin_.update(Eigen::Map<const Eigen::VectorXd>(in(0).data(), n_));
  out(0)(0, 0) = kin_.manipulability();
}

}  // namespace blockrun::blocks
