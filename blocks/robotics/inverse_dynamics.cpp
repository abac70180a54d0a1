#include "blocks/robotics/inverse_dynamics.hpp"

#include "blocks/robotics/dynamics_support.hpp"

namespace blockrun::blocks {

BlockInfo InverseDynamics::info() {
  return BlockInfo("InverseDynamics", "robotics",
                   "The joint torques that give the joint accelerations qdd at (q, qd): tau = B(q) qdd + "
                   "C(q, qd) qd + G(q) = B(q) qdd + h(q, qd), by the recursive Newton-Euler algorithm (O(n); B "
                   "is not formed). Fed with qdd_d + Kv (qd_d - qd) + Kp (q_d - q) it is the whole computed-"
                   "torque law tau = B(q) tau' + h(q, qd) in one block. Needs the robot's link masses and "
                   "inertias (docs/diagram-format.md#5-robots); a robot without them is refused.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`), with link inertias"))
      .input("q", "the joint positions, n x 1")
      .input("qd", "the joint velocities, n x 1")
      .input("qdd", "the joint accelerations, n x 1")
      .output("tau", "the joint torques (forces for prismatic joints), n x 1");
}

InverseDynamics::InverseDynamics(const Params& params)
    : DynamicsBlock(params) {
  add_input("q", /*feedthrough=*/true);
  add_input("qd", /*feedthrough=*/true);
  add_input("qdd", /*feedthrough=*/true);
  add_output("tau");
}

void InverseDynamics::infer_sizes(SizeContext& sizes) {
  expect_joint_inputs(sizes, {"q", "qd", "qdd"});
  sizes.set_output(0, {n_, 1});
}

void InverseDynamics::output(const Step&) {
  const Eigen::Map<const Eigen::VectorXd> q(in(0).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> qd(in(1).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> qdd(in(2).data(), n_);
  Eigen::Map<Eigen::VectorXd> tau(out(0).data(), n_);
  dyn_.inverse_dynamics(q, qd, qdd, tau);
}

}  // namespace blockrun::blocks
