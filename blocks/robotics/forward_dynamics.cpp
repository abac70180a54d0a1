#include "blocks/robotics/forward_dynamics.hpp"

#include <algorithm>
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
    : DynamicsBlock(params), llt_(n_) {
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

void ForwardDynamics::initialize() { share_dynamics(); }

namespace {
// Positive definite in floating point, not merely by the sign of a pivot: a joint that moves no
// mass leaves a pivot of round-off size, and solving with it would give a huge, meaningless qdd.
bool pivot_acceptable(double l, double tolerance) { return l * l > tolerance && std::isfinite(l); }

// qdd = B^-1 (tau - h) for n = 1 or 2 by B = L L^T, in plain arithmetic: at these sizes, the very
// operations of Eigen's LLT<MatrixXd> (compute, then solveInPlace: L x = b, then L^T x = b, each
// division skipped where the value divided is zero) in their order, so the same numbers, without
// its dynamic-size set-up. False where LLT fails or a pivot is not acceptable; qdd is then left as
// it was.
bool solve_small(int n, const Eigen::MatrixXd& B, const double* tau, const double* h, double* qdd) {
  const double b00 = B(0, 0);
  if (b00 <= 0) return false;
  const double l00 = std::sqrt(b00);
  const double eps = std::numeric_limits<double>::epsilon();
  if (n == 1) {
    if (!pivot_acceptable(l00, eps * std::abs(b00))) return false;
    double x0 = tau[0] - h[0];
    if (x0 != 0) x0 /= l00;
    if (x0 != 0) x0 /= l00;
    qdd[0] = x0;
    return true;
  }
  const double l10 = B(1, 0) / l00;
  const double d = B(1, 1) - l10 * l10;
  if (d <= 0) return false;
  const double l11 = std::sqrt(d);
  const double tolerance = 2 * eps * std::max(std::abs(b00), std::abs(B(1, 1)));
  if (!pivot_acceptable(l00, tolerance) || !pivot_acceptable(l11, tolerance)) return false;
  double x0 = tau[0] - h[0], x1 = tau[1] - h[1];
  if (x0 != 0) {  // L x = b
    x0 /= l00;
    x1 -= x0 * l10;
  }
  if (x1 != 0) x1 /= l11;
  if (x1 != 0) x1 /= l11;  // L^T x = b
  x0 -= l10 * x1;
  if (x0 != 0) x0 /= l00;
  qdd[0] = x0;
  qdd[1] = x1;
  return true;
}
}  // namespace

void ForwardDynamics::output(const Step& step) {
  const double* const q = in(0).data();
  shared_->at(q, in(1).data());  // B(q), h(q, qd): the controller's model may have computed them
  const Eigen::MatrixXd& B = shared_->B();
  if (n_ == 1 || n_ == 2) {
    if (!solve_small(n_, B, in(2).data(), shared_->h().data(), out(0).data())) refuse(step, q, B);
    return;
  }
  llt_.compute(B);
  bool ok = llt_.info() == Eigen::Success;
  if (ok) {
    const double scale = B.diagonal().cwiseAbs().maxCoeff();
    const double tolerance = n_ * std::numeric_limits<double>::epsilon() * scale;
    const auto& L = llt_.matrixLLT();  // a reference: a copy would allocate at every call
    for (int i = 0; i < n_ && ok; ++i) ok = pivot_acceptable(L(i, i), tolerance);
  }
  if (!ok) refuse(step, q, B);
  Eigen::Map<Eigen::VectorXd> qdd(out(0).data(), n_);
  qdd = Eigen::Map<const Eigen::VectorXd>(in(2).data(), n_) - shared_->h();
  llt_.solveInPlace(qdd);
}

void ForwardDynamics::refuse(const Step& step, const double* q, const Eigen::MatrixXd& B) const {
  std::ostringstream text;
  text.precision(6);
  text << "the inertia matrix B(q) of robot '" << robot_->name
       << "' is not positive definite (some joint moves no mass or inertia, so qdd = B^-1 (tau - h) is not "
          "defined): q = [";
  for (int i = 0; i < n_; ++i) text << (i ? ", " : "") << q[i];
  text << "], B = [";
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c < n_; ++c) text << (c ? ", " : (r ? "; " : "")) << B(r, c);
  text << "]";
  throw run_failure(step, text.str());
}

}  // namespace blockrun::blocks
