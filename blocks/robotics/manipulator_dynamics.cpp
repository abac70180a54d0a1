#include "blocks/robotics/manipulator_dynamics.hpp"

#include <algorithm>

#include "blocks/robotics/dynamics_support.hpp"

namespace blockrun::blocks {

BlockInfo ManipulatorDynamics::info() {
  return BlockInfo("ManipulatorDynamics", "robotics",
                   "The terms of the manipulator's joint-space dynamic model tau = B(q) qdd + C(q, qd) qd + G(q) "
                   "= B(q) qdd + h(q, qd): B(q), the n x n symmetric positive definite inertia matrix (composite-"
                   "rigid-body algorithm), and h(q, qd) = C(q, qd) qd + G(q), the n x 1 centrifugal, Coriolis and "
                   "gravity torques (recursive Newton-Euler with qdd = 0). With a Product (matrix) and a Sum it "
                   "makes the model-based law tau = B(q) tau' + h(q, qd) of computed-torque control. Needs the "
                   "robot's link masses and inertias (docs/diagram-format.md#5-robots); a robot without them is refused.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`), with link inertias"))
      .input("q", "the joint positions, n x 1")
      .input("qd", "the joint velocities, n x 1")
      .output("B", "the joint-space inertia matrix B(q), n x n")
      .output("h", "h(q, qd) = C(q, qd) qd + G(q), n x 1");
}

ManipulatorDynamics::ManipulatorDynamics(const Params& params)
    : DynamicsBlock(params) {
  add_input("q", /*feedthrough=*/true);
  add_input("qd", /*feedthrough=*/true);
  add_output("B");
  add_output("h");
  declare_output_repeatable();
}

void ManipulatorDynamics::infer_sizes(SizeContext& sizes) {
  expect_joint_inputs(sizes, {"q", "qd"});
  sizes.set_output(0, {n_, n_});
  sizes.set_output(1, {n_, 1});
}

void ManipulatorDynamics::initialize() {
  if (output_used(0) && output_used(1)) share_dynamics();
}

void ManipulatorDynamics::output(const Step&) {
  const Eigen::Map<const Eigen::VectorXd> q(in(0).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> qd(in(1).data(), n_);
  if (output_used(0) && output_used(1)) {
    shared_->at(q.data(), qd.data());  // a ForwardDynamics of the same robot and q, qd takes them too
    copy_values(shared_->B().data(), n_ * n_, out(0).data());  // inline, as in SharedDynamics
    copy_values(shared_->h().data(), n_, out(1).data());
    return;
  }
  if (output_used(0)) {
    Eigen::Map<Eigen::MatrixXd> B(out(0).data(), n_, n_);
    dyn_.inertia_matrix(q, B);
  }
  if (output_used(1)) {
    Eigen::Map<Eigen::VectorXd> h(out(1).data(), n_);
    dyn_.nonlinear_effects(q, qd, h);
  }
}

}  // namespace blockrun::blocks
