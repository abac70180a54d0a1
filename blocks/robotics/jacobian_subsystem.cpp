#include "blocks/robotics/jacobian_subsystem.hpp"

#include "blocks/robotics/robot_cache.hpp"

namespace blockrun::blocks {

BlockInfo JacobianSubsystem::info() {
  return BlockInfo("JacobianSubsystem", "robotics",
                   "The Jacobian of a DH or URDF robot and its inverse. J is the m x n analytic Jacobian of the "
                   "task coordinates: rows x, y, z are the linear velocity of the end effector, row phi the z "
                   "component of its angular velocity, rows roll, pitch, yaw those of T^-1 J_omega (T the "
                   "Z-Y-X Euler-angle rate matrix, w = T [roll' pitch' yaw']; the run stops at pitch = +-pi/2, "
                   "where T is singular); column i is [s_i z_i x (p_e - p_i); s_i z_i] for a "
                   "revolute joint and [s_i z_i; 0] for a prismatic one (z_i, p_i: joint i's axis and a point "
                   "of it, p_e: the end effector, s_i: the joint's scale). With geometric = true J is the full "
                   "6 x n geometric Jacobian in the base frame, rows vx, vy, vz, wx, wy, wz. Jpinv is the "
                   "Moore-Penrose pseudo-inverse J^+ = V S^+ U^T from the SVD J = U S V^T, singular values "
                   "below max(m, n) * eps * sigma_max treated as zero (MATLAB's pinv; J^-1 for a square "
                   "regular J); with damping lambda > 0 the damped least-squares inverse "
                   "J^T (J J^T + lambda^2 I)^-1. Jpinv is not computed when nothing reads it.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`)"))
      .param(ParamSpec::strings("task", Json::array({"x", "y", "z"}),
                                "the task coordinates, from x, y, z, phi, roll, pitch, yaw (ignored with geometric = true)"))
      .param(ParamSpec::number("damping", 0, "lambda >= 0 of the damped least-squares inverse (0: pinv)"))
      .param(ParamSpec::boolean("geometric", false, "true: J is the 6 x n geometric Jacobian"))
      .input("q", "the joint values, n x 1")
      .output("J", "the m x n task Jacobian (6 x n with geometric = true)")
      .output("Jpinv", "its pseudo-inverse (or damped inverse), n x m");
}

namespace {
robot::JacobianInverse make_inverse(const Params& params, int rows, int cols) {
  try {
    return robot::JacobianInverse(rows, cols, params.number("damping"));
  } catch (const Error& e) {
    throw params.error("damping", e.message(), e.hint());
  }
}
}  // namespace

JacobianSubsystem::JacobianSubsystem(const Params& params)
    : ChainBlock(params, params.boolean("geometric") ? robot::default_task() : task_param(params)),
      geometric_(params.boolean("geometric")),
      rows_(geometric_ ? 6 : kin_.task_size()),
      inverse_(make_inverse(params, rows_, n_)) {
  add_input("q", /*feedthrough=*/true);
  add_output("J");
  add_output("Jpinv");
}

void JacobianSubsystem::infer_sizes(SizeContext& sizes) {
  expect_joint_vector(sizes, 0, kin_.robot());
  sizes.set_output(0, {rows_, n_});
  sizes.set_output(1, {n_, rows_});
}

void JacobianSubsystem::output(const Step& step) {
  const bool want_J = output_used(0), want_inverse = output_used(1);
  if (!want_J && !want_inverse) return;
  const robot::Kinematics& kin = chain_->at(in(0).data());
  auto J = out(0);  // written even when unused: it is the inverse's input
  if (!geometric_ && kin.task_has_euler() && kin.at_euler_singularity()) [[unlikely]]
    throw run_failure(step, euler_singularity_message());
  if (geometric_)
    kin.geometric_jacobian(J);
  else
    kin.jacobian(J);
  if (want_inverse) {
    auto Jpinv = out(1);
    inverse_.compute(J, Jpinv);
  }
}

}  // namespace blockrun::blocks
