#include "blocks/robotics/manipulator_energy.hpp"

#include "blocks/robotics/dynamics_support.hpp"

namespace blockrun::blocks {

BlockInfo ManipulatorEnergy::info() {
  return BlockInfo("ManipulatorEnergy", "robotics",
                   "The manipulator's mechanical energy, for logging: kinetic T = sum_i (1/2 m_i |v_ci|^2 + "
                   "1/2 w_i . I_i w_i) = 1/2 qd^T B(q) qd, potential U = - sum_i m_i g . p_ci (p_ci the world "
                   "position of link i's centre of mass; U = 0 with every centre of mass at the world origin) "
                   "and E = T + U. An unactuated, frictionless arm keeps E constant: its drift measures the "
                   "integrator. Needs the robot's link masses and inertias (docs/diagram-format.md#5-robots).")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`), with link inertias"))
      .input("q", "the joint positions, n x 1")
      .input("qd", "the joint velocities, n x 1")
      .output("E", "the total energy T + U, 1x1")
      .output("T", "the kinetic energy, 1x1")
      .output("U", "the potential energy, 1x1");
}

ManipulatorEnergy::ManipulatorEnergy(const Params& params)
    : DynamicsBlock(params) {
  add_input("q", /*feedthrough=*/true);
  add_input("qd", /*feedthrough=*/true);
  add_output("E");
  add_output("T");
  add_output("U");
}

void ManipulatorEnergy::infer_sizes(SizeContext& sizes) {
  expect_joint_inputs(sizes, {"q", "qd"});
  for (int i = 0; i < 3; ++i) sizes.set_output(i, {1, 1});
}

void ManipulatorEnergy::output(const Step&) {
  const Eigen::Map<const Eigen::VectorXd> q(in(0).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> qd(in(1).data(), n_);
  const double T = dyn_.kinetic_energy(q, qd);
  const double U = dyn_.potential_energy(q);
  out(0)(0, 0) = T + U;
  out(1)(0, 0) = T;
  out(2)(0, 0) = U;
}

}  // namespace blockrun::blocks
