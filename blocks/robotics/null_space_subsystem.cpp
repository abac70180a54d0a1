#include "blocks/robotics/null_space_subsystem.hpp"

#include "blocks/robotics/robot_cache.hpp"

namespace blockrun::blocks {

BlockInfo NullSpaceSubsystem::info() {
  return BlockInfo("NullSpaceSubsystem", "robotics",
                   "The null-space term of redundancy resolution: qdot0 = (I - Jpinv*J) * k0 * grad w(q), joint "
                   "motion that leaves the task (J qdot0 = 0 where Jpinv is J's pseudo-inverse) alone and climbs "
                   "the objective w. joint_limits: w(q) = -1/(2n) sum_i ((q_i - qbar_i)/(qmax_i - qmin_i))^2, "
                   "qbar_i the middle of joint i's range, grad w_i = -(1/n) (q_i - qbar_i)/(qmax_i - qmin_i)^2 "
                   "(every joint needs finite limits). manipulability: w(q) = sqrt(det(J(q) J(q)^T)) of the "
                   "block's own `task`, its gradient analytic (dw/dq_k = w tr((J J^T)^-1 J dJ/dq_k^T), 0 at a "
                   "singularity). k0 >= 0 (default 1; 0 turns the term off). J must be m x n, m = the length "
                   "of `task` (with joint_limits and no `task` given, any m), and Jpinv n x m. Output w is the "
                   "objective's value, for logging.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`)"))
      .param(ParamSpec::choice("objective", {"joint_limits", "manipulability"}, "joint_limits",
                               "joint_limits: stay near the middle of the joint ranges; manipulability: "
                               "sqrt(det(J J^T))"))
      .param(ParamSpec::number("k0", 1, "the gain k0 >= 0 of the gradient (0: qdot0 = 0)"))
      .param(ParamSpec::strings("task", Json::array({"x", "y", "z"}),
                                "the task coordinates of J (and of manipulability), from x, y, z, phi"))
      .input("q", "the joint values, n x 1")
      .input("J", "the task Jacobian, m x n")
      .input("Jpinv", "its pseudo-inverse, n x m")
      .output("qdot0", "the null-space joint velocity, n x 1")
      .output("w", "the objective w(q), 1x1");
}

namespace {
robot::NullSpace make_null_space(const Params& params, const robot::Robot& robot) {
  const robot::Objective objective = robot::objective_from_name(params.string("objective"));
  const robot::Task task = task_param(params);
  if (objective == robot::Objective::Manipulability) (void)make_kinematics(params, robot, task);  // phi refused at `task`
  try {
    return robot::NullSpace(robot, objective, params.number("k0"), task);
  } catch (const Error& e) {
    const bool about_k0 = e.message().rfind("k0", 0) == 0;
    throw params.error(about_k0 ? "k0" : "objective", e.message(), e.hint());
  }
}
}  // namespace

NullSpaceSubsystem::NullSpaceSubsystem(const Params& params)
    : Block(params),
      robot_(*cached_robot(params.definition("robot"))),
      null_space_(make_null_space(params, robot_)),
      n_(robot_.dof()) {
  if (null_space_.objective() == robot::Objective::Manipulability || params.given("task"))
    m_ = static_cast<int>(task_param(params).size());
  add_input("q", /*feedthrough=*/true);
  add_input("J", /*feedthrough=*/true);
  add_input("Jpinv", /*feedthrough=*/true);
  add_output("qdot0");
  add_output("w");
}

void NullSpaceSubsystem::infer_sizes(SizeContext& sizes) {
  expect_joint_vector(sizes, 0, robot_);
  const std::string robot = "robot '" + robot_.name + "'";
  const Size J = sizes.input(1);
  const std::string want_J = m_ ? std::to_string(*m_) + "x" + std::to_string(n_) : "m x " + std::to_string(n_);
  if (J.cols != n_ || (m_ && J.rows != *m_) || J.rows > robot::kMaxTaskRows)
    throw sizes.input_error(1, "J is " + J.str() + " but " + robot + " with " +
                                   (m_ ? "task of " + std::to_string(*m_) + " coordinates" : std::string("its joints")) +
                                   " needs " + want_J,
                            m_ ? "feed the Jacobian of the same task (a JacobianSubsystem with the same `task`)"
                               : "feed a task Jacobian with one column per joint and at most 6 rows");
  const Size Jpinv = sizes.input(2);
  if (!(Jpinv == Size{n_, J.rows}))
    throw sizes.input_error(2, "Jpinv is " + Jpinv.str() + " but J is " + J.str() + ", so its inverse is " +
                                   std::to_string(n_) + "x" + std::to_string(J.rows),
                            "feed the JacobianSubsystem's Jpinv of the same J");
  rows_ = J.rows;
  sizes.set_output(0, {n_, 1});
  sizes.set_output(1, {1, 1});
}

void NullSpaceSubsystem::output(const Step&) {
  const Eigen::Map<const Eigen::VectorXd> q(in(0).data(), n_);
  auto w = out(1);
  if (!output_used(0)) {
    if (output_used(1)) w(0, 0) = null_space_.value(q);
    return;
  }
  Eigen::Map<Eigen::VectorXd> qdot0(out(0).data(), n_);
  w(0, 0) = null_space_.compute(q, in(1), in(2), qdot0);
}

}  // namespace blockrun::blocks
