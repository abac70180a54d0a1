#include "blocks/robotics/forward_dynamics.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "blocks/robotics/dynamics_support.hpp"

namespace blockrun::blocks {

BlockInfo ForwardDynamics::info() {
  return BlockInfo("ForwardDynamics", "robotics",
                   "The manipulator as a plant: the joint accelerations qdd = B(q)^-1 (tau - h(q, qd)) that the "
                   "joint torques tau produce, from tau = B(q) qdd + C(q, qd) qd + G(q) with h = C qd + G "
                   "(B by the composite-rigid-body algorithm, h by recursive Newton-Euler, then a Cholesky "
                   "solve; nothing is inverted). Integrate qdd twice (two DiscreteIntegrators: qdd -> qd -> q) "
                   "to simulate the arm: forward Euler on both is explicit Euler; backward_euler on the second "
                   "(q) gives semi-implicit Euler, whose energy error on an unactuated arm is far smaller (bounded "
                   "when B is constant, where it is symplectic). A B(q) that is not positive definite (a joint that moves no mass or inertia) stops "
                   "the run naming the block, the step and the time. Needs the robot's link masses and "
                   "inertias (docs/diagram-format.md#5-robots); a robot without them is refused.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`), with link inertias"))
      .input("q", "the joint positions, n x 1")
      .input("qd", "the joint velocities, n x 1")
      .input("tau", "the joint torques (forces for prismatic joints), n x 1")
      .output("qdd", "the joint accelerations, n x 1");
}

ForwardDynamics::ForwardDynamics(const Params& params)
    : DynamicsBlock(params),
      B_(n_, n_),
      h_(n_),
      llt_(n_) {
  add_input("q", /*feedthrough=*/true);
  add_input("qd", /*feedthrough=*/true);
  add_input("tau", /*feedthrough=*/true);
  add_output("qdd");
  declare_output_repeatable();
}

void ForwardDynamics::infer_sizes(SizeContext& sizes) {
  expect_joint_inputs(sizes, {"q", "qd", "tau"});
  sizes.set_output(0, {n_, 1});
}

void ForwardDynamics::output(const Step& step) {
  const Eigen::Map<const Eigen::VectorXd> q(in(0).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> qd(in(1).data(), n_);
  const Eigen::Map<const Eigen::VectorXd> tau(in(2).data(), n_);
  Eigen::Map<Eigen::VectorXd> qdd(out(0).data(), n_);
  dyn_.inertia_and_effects(q, qd, B_, h_);
  llt_.compute(B_);
  // Positive definite in floating point, not merely by the sign of a pivot: a joint that moves no
  // mass leaves a pivot of round-off size, and solving with it would give a huge, meaningless qdd.
  bool ok = llt_.info() == Eigen::Success;
  if (ok) {
    const double scale = B_.diagonal().cwiseAbs().maxCoeff();
    const double tolerance = n_ * std::numeric_limits<double>::epsilon() * scale;
    const auto& L = llt_.matrixLLT();  // a reference: a copy would allocate at every call
    for (int i = 0; i < n_ && ok; ++i) ok = L(i, i) * L(i, i) > tolerance && std::isfinite(L(i, i));
  }
  if (!ok) {
    std::ostringstream text;
    text.precision(6);
    text << "the inertia matrix B(q) of robot '" << robot_->name
         << "' is not positive definite (some joint moves no mass or inertia, so qdd = B^-1 (tau - h) is not "
            "defined): q = [";
    for (int i = 0; i < n_; ++i) text << (i ? ", " : "") << q(i);
    text << "], B = [";
    for (int r = 0; r < n_; ++r)
      for (int c = 0; c < n_; ++c) text << (c ? ", " : (r ? "; " : "")) << B_(r, c);
    text << "]";
    throw run_failure(step, text.str());
  }
  qdd = tau - h_;
  llt_.solveInPlace(qdd);
}

}  // namespace blockrun::blocks
