// The two-link arm's control design (diagrams/control/arm_plant.json, arm_lqr_hold.json and
// diagrams/README.md, "Control design: the two-link arm"): the plant linearized about hanging at
// rest and while it swings, against complex-step derivatives of its closed-form dynamics; the
// arm trimmed at a held pose (tau = g(q*)) against the library's gravity torques; and the LQR
// gain of diagrams/control/lqr_arm.m closed around the nonlinear arm.
//
// The closed form: planar2 (diagrams/robots/planar2.json) is a planar arm in a vertical plane,
// gravity g0 = 9.81 along -y, q = 0 both links horizontal along +x; links a1 = a2 = 1 m, uniform
// rods of m1 = 5 kg, m2 = 3 kg with the centre of mass mid-link (lc = 0.5 m) and inertias
// I_i = m_i (3 r^2 + L^2)/12 about it (r = 2 cm). With c2 = cos q2, s2 = sin q2, H = m2 a1 lc2:
//   B11 = I1 + m1 lc1^2 + I2 + m2 (a1^2 + lc2^2 + 2 a1 lc2 c2),  B12 = I2 + m2 (lc2^2 + a1 lc2 c2),
//   B22 = I2 + m2 lc2^2,
//   C(q, qd) qd = [-H s2 (2 qd1 qd2 + qd2^2);  H s2 qd1^2],
//   g(q) = [(m1 lc1 + m2 a1) g0 cos q1 + m2 lc2 g0 cos(q1 + q2);  m2 lc2 g0 cos(q1 + q2)],
// and x = [q; qd], x' = [qd; B(q)^-1 (tau - C(q, qd) qd - g(q))].
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <iostream>
#include <algorithm>
#include <complex>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/analysis/linearize.hpp"
#include "engine/analysis/trim.hpp"
#include "engine/compile/program.hpp"
#include "engine/load/diagram.hpp"
#include "engine/run/simulator.hpp"

namespace arm_control_test {
namespace {

using blockrun::Json;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kControl = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/control/";

const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

// x' = f(x, tau) of the closed form above, for any scalar (complex for the complex step).
template <class T>
std::array<T, 4> arm_derivative(const std::array<T, 4>& x, const std::array<T, 2>& tau) {
  const double m1 = 5, m2 = 3, a1 = 1, lc1 = 0.5, lc2 = 0.5, g0 = 9.81;
  const double I1 = 5 * 1.0012 / 12, I2 = 3 * 1.0012 / 12;
  const T q1 = x[0], q2 = x[1], qd1 = x[2], qd2 = x[3];
  const T c2 = cos(q2), s2 = sin(q2), H = m2 * a1 * lc2 * s2;
  const T B11 = I1 + m1 * lc1 * lc1 + I2 + m2 * (a1 * a1 + lc2 * lc2 + 2 * a1 * lc2 * c2);
  const T B12 = I2 + m2 * (lc2 * lc2 + a1 * lc2 * c2);
  const T B22 = I2 + m2 * lc2 * lc2;
  const T h1 = -H * (2.0 * qd1 * qd2 + qd2 * qd2) + (m1 * lc1 + m2 * a1) * g0 * cos(q1) + m2 * lc2 * g0 * cos(q1 + q2);
  const T h2 = H * qd1 * qd1 + m2 * lc2 * g0 * cos(q1 + q2);
  const T r1 = tau[0] - h1, r2 = tau[1] - h2, det = B11 * B22 - B12 * B12;
  return {qd1, qd2, (B22 * r1 - B12 * r2) / det, (B11 * r2 - B12 * r1) / det};
}

// [A B] of the closed form at (x, tau) by the complex step: df/dv = Im f(v + i h) / h, h = 1e-30,
// exact to rounding (no difference is taken).
MatrixXd complex_step_jacobian(const VectorXd& x, const VectorXd& tau) {
  using C = std::complex<double>;
  const double h = 1e-30;
  MatrixXd J(4, 6);
  for (int j = 0; j < 6; ++j) {
    std::array<C, 4> xc{x(0), x(1), x(2), x(3)};
    std::array<C, 2> tc{tau(0), tau(1)};
    if (j < 4) xc[j] += C(0, h); else tc[j - 4] += C(0, h);
    const std::array<C, 4> f = arm_derivative(xc, tc);
    for (int i = 0; i < 4; ++i) J(i, j) = f[i].imag() / h;
  }
  return J;
}

blockrun::robot::Robot planar2() {
  return blockrun::robot::robot_from_file(std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/planar2.json", "planar2");
}

// g(q) = RNEA(q, 0, 0), the library's gravity torques.
VectorXd library_gravity(const VectorXd& q) {
  blockrun::robot::Dynamics dynamics(planar2());
  VectorXd g(2);
  dynamics.gravity_torques(q, g);
  return g;
}

std::shared_ptr<const blockrun::Diagram> load(const std::string& name) {
  return blockrun::load_diagram(kControl + name, registry());
}

std::unique_ptr<blockrun::PointModel> point_model(const std::string& name, std::vector<std::pair<std::string, Json>> overrides,
                                                  const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                                                  const blockrun::OperatingPointChoice& point = {}) {
  static std::vector<std::shared_ptr<const blockrun::Diagram>> kept;  // the model outlives its diagram
  kept.push_back(load(name));
  blockrun::CompileOptions options;
  options.overrides = std::move(overrides);
  return std::make_unique<blockrun::PointModel>(*kept.back(), registry(), options, inputs, outputs, point);
}

// The permutation from the model's states to [q1, q2, qd1, qd2]: row i of P picks state "q[i]"...
MatrixXd to_closed_form_order(const std::vector<std::string>& states) {
  const std::vector<std::string> order = {"q[1]", "q[2]", "qd[1]", "qd[2]"};
  MatrixXd P = MatrixXd::Zero(4, static_cast<Eigen::Index>(states.size()));
  for (int i = 0; i < 4; ++i) {
    const auto it = std::find(states.begin(), states.end(), order[i]);
    EXPECT_NE(it, states.end()) << order[i];
    if (it != states.end()) P(i, it - states.begin()) = 1;
  }
  return P;
}

struct PlantAtPoint {
  MatrixXd A, B;  // in the closed form's order [q; qd]
  VectorXd x;     // the operating point, same order
};

PlantAtPoint linearized_plant(std::vector<std::pair<std::string, Json>> overrides, const blockrun::OperatingPointChoice& point = {}) {
  auto model = point_model("arm_plant.json", std::move(overrides), {"tau"}, {"q"}, point);
  const blockrun::LinearModel lin = blockrun::linearize(*model);
  EXPECT_EQ(lin.inputs, (std::vector<std::string>{"tau.out[1]", "tau.out[2]"}));
  const MatrixXd P = to_closed_form_order(lin.states);
  return {P * lin.A * P.transpose(), P * lin.B, P * model->x0()};
}

// max |a - b| over max(1, max |b|).
double relative_error(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(ArmControl, TheClosedFormIsTheLibrarysDynamics) {
  blockrun::robot::Dynamics dynamics(planar2());
  const VectorXd q = (VectorXd(2) << 0.7, -1.1).finished(), qd = (VectorXd(2) << 0.4, -2.0).finished();
  const VectorXd tau = (VectorXd(2) << 3.0, -1.5).finished();
  VectorXd qdd(2);
  dynamics.forward_dynamics(q, qd, tau, qdd);
  const std::array<double, 4> f = arm_derivative<double>({q(0), q(1), qd(0), qd(1)}, {tau(0), tau(1)});
  EXPECT_NEAR(f[2], qdd(0), 1e-12 * std::abs(qdd(0)));
  EXPECT_NEAR(f[3], qdd(1), 1e-12 * std::abs(qdd(1)));
}

// Hanging at rest: q = [-pi/2, 0] (planar2's gravity is -y), qd = 0, tau = 0. A = [0 I; -B^-1 dg/dq 0],
// so the eigenvalues are +-i w1, +-i w2: the two pendulum modes, undamped.
TEST(ArmControl, HangingAtRestIsTheComplexStepJacobian) {
  const PlantAtPoint plant = linearized_plant({});
  const VectorXd x0 = (VectorXd(4) << -M_PI / 2, 0, 0, 0).finished();
  ASSERT_LT((plant.x - x0).norm(), 1e-15);
  const MatrixXd J = complex_step_jacobian(x0, VectorXd::Zero(2));
  EXPECT_LT(relative_error(plant.A, J.leftCols(4)), 1e-8) << plant.A << "\n\n" << J.leftCols(4);
  EXPECT_LT(relative_error(plant.B, J.rightCols(2)), 1e-8) << plant.B << "\n\n" << J.rightCols(2);
  std::cout << "[claim] hanging: A, B against the complex step: " << relative_error(plant.A, J.leftCols(4)) << ", "
            << relative_error(plant.B, J.rightCols(2)) << "\n";
  const Eigen::VectorXcd lambda = plant.A.eigenvalues(), exact = J.leftCols(4).eigenvalues();
  std::vector<double> w, w_exact;
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(std::abs(lambda(i).real()), 1e-6) << lambda(i);
    w.push_back(std::abs(lambda(i).imag()));
    w_exact.push_back(std::abs(exact(i).imag()));
  }
  std::sort(w.begin(), w.end());
  std::sort(w_exact.begin(), w_exact.end());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], w_exact[i], 1e-8 * w_exact[i]);
  // The numbers of diagrams/README.md: +-2.7600094i, +-6.5645713i (rad/s).
  EXPECT_NEAR(w[0], 2.7600094, 1e-7);
  EXPECT_NEAR(w[2], 6.5645713, 1e-7);
}

// Released from horizontal (q = 0), linearized at t = 0.5 s while it swings (qd != 0: the
// Coriolis terms enter A).
TEST(ArmControl, WhileMovingIsTheComplexStepJacobian) {
  blockrun::OperatingPointChoice at;
  at.at = 0.5;
  const PlantAtPoint plant = linearized_plant({{"q_initial", Json::array({0, 0})}}, at);
  ASSERT_GT(plant.x.tail(2).cwiseAbs().minCoeff(), 0.5) << plant.x.transpose();  // really moving
  const MatrixXd J = complex_step_jacobian(plant.x, VectorXd::Zero(2));
  EXPECT_LT(relative_error(plant.A, J.leftCols(4)), 1e-8) << plant.A << "\n\n" << J.leftCols(4);
  EXPECT_LT(relative_error(plant.B, J.rightCols(2)), 1e-8) << plant.B << "\n\n" << J.rightCols(2);
  std::cout << "[claim] moving (t = 0.5, x = " << plant.x.transpose() << "): A, B against the complex step: "
            << relative_error(plant.A, J.leftCols(4)) << ", " << relative_error(plant.B, J.rightCols(2)) << "\n";
}

const VectorXd kHeldPose = (VectorXd(2) << 0.5, -0.3).finished();

// Held at q* = [0.5, -0.3]: the states q fixed, qd and the torque free (4 unknowns, 4 equations
// x' = 0), so qd = 0 and tau = g(q*).
TEST(ArmControl, TrimAtAPoseIsTheGravityTorque) {
  auto model = point_model("arm_plant.json", {}, {"tau"}, {});
  blockrun::TrimRequest request;
  request.fixed = {{"q", {kHeldPose(0), kHeldPose(1)}}};
  const blockrun::TrimResult r = blockrun::trim(*model, request);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.unknowns, 4);
  EXPECT_EQ(r.equations, 4);
  const VectorXd g = library_gravity(kHeldPose);
  EXPECT_LT((r.u - g).cwiseAbs().maxCoeff(), 1e-10) << r.u.transpose() << " against " << g.transpose();
  std::cout.precision(17);
  std::cout << "[claim] trim at q*: tau = " << r.u.transpose() << ", |tau - g(q*)| = " << (r.u - g).cwiseAbs().maxCoeff() << "\n";
  std::cout.precision(6);
  const MatrixXd P = to_closed_form_order(model->state_names());
  const VectorXd x = P * r.x;
  EXPECT_LT((x.head(2) - kHeldPose).norm(), 1e-15);
  EXPECT_LT(x.tail(2).cwiseAbs().maxCoeff(), 1e-10);
}

Json diagram_parameter(const std::string& file, const std::string& name) {
  std::ifstream in(kControl + file);
  return Json::parse(in)["parameters"][name];
}

MatrixXd matrix_of(const Json& rows) {
  MatrixXd M(rows.size(), rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) M(i, j) = rows[i][j].get<double>();
  return M;
}

// The held pose's model, as the README's commands make it: q_initial = q*, tau_hold = g(q*).
PlantAtPoint held_plant() {
  const VectorXd g = library_gravity(kHeldPose);
  return linearized_plant({{"q_initial", Json::array({kHeldPose(0), kHeldPose(1)})}, {"tau_hold", Json::array({g(0), g(1)})}});
}

TEST(ArmControl, TheHoldDiagramsTorqueAndPoseAreTheTrimmedOnes) {
  const MatrixXd q_star = matrix_of(Json::array({diagram_parameter("arm_lqr_hold.json", "q_star")})).transpose();
  const MatrixXd tau_hold = matrix_of(Json::array({diagram_parameter("arm_lqr_hold.json", "tau_hold")})).transpose();
  EXPECT_LT((q_star - kHeldPose).norm(), 1e-15);
  EXPECT_LT((tau_hold - library_gravity(kHeldPose)).cwiseAbs().maxCoeff(), 1e-10);
}

// The held pose's linear model is the complex-step one too (x' = 0 there: an equilibrium).
TEST(ArmControl, TheHeldPoseIsAnEquilibriumAndItsModelTheComplexStepOne) {
  const PlantAtPoint plant = held_plant();
  const VectorXd g = library_gravity(kHeldPose);
  const std::array<double, 4> f = arm_derivative<double>({kHeldPose(0), kHeldPose(1), 0, 0}, {g(0), g(1)});
  for (double v : f) EXPECT_LT(std::abs(v), 1e-12);
  const MatrixXd J = complex_step_jacobian(plant.x, g);
  EXPECT_LT(relative_error(plant.A, J.leftCols(4)), 1e-8);
  EXPECT_LT(relative_error(plant.B, J.rightCols(2)), 1e-8);
}

// u = g(q*) - K [q - q*; qd] around the nonlinear arm from a perturbed pose holds q*, and the
// closed loop's linearization has the eigenvalues of A - B K, all in the left half-plane.
TEST(ArmControl, TheLqrGainHoldsThePose) {
  const MatrixXd K = matrix_of(diagram_parameter("arm_lqr_hold.json", "K"));
  ASSERT_EQ(K.rows(), 2);
  ASSERT_EQ(K.cols(), 4);

  const auto model = load("arm_lqr_hold.json");
  blockrun::Simulator sim(blockrun::compile(*model, registry(), {}));
  const blockrun::RunResult result = sim.run();
  ASSERT_TRUE(result.completed) << (result.failure ? result.failure->what() : "");
  const MatrixXd q = sim.log("log_q");
  EXPECT_GT((q.row(0).tail(2).transpose() - kHeldPose).norm(), 0.1);  // starts away from q*
  double worst_after_5s = 0;
  for (Eigen::Index r = 0; r < q.rows(); ++r)
    if (q(r, 0) >= 5 - 1e-9) worst_after_5s = std::max(worst_after_5s, (q.row(r).tail(2).transpose() - kHeldPose).cwiseAbs().maxCoeff());
  EXPECT_LT(worst_after_5s, 1e-6);
  std::cout << "[claim] LQR hold: max |q - q*| after 5 s " << worst_after_5s << "\n";

  const PlantAtPoint plant = held_plant();
  const MatrixXd A_K = plant.A - plant.B * K;
  // At the held pose itself (the diagram starts 0.2 rad away from it).
  auto closed = point_model("arm_lqr_hold.json", {{"q_initial", Json::array({kHeldPose(0), kHeldPose(1)})}}, {"tau_hold"}, {"q"});
  const blockrun::LinearModel lin = blockrun::linearize(*closed);
  ASSERT_EQ(lin.A.rows(), 4);
  auto sorted = [](const Eigen::VectorXcd& v) {
    std::vector<std::complex<double>> s(v.data(), v.data() + v.size());
    std::sort(s.begin(), s.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
    return s;
  };
  const auto expected = sorted(A_K.eigenvalues()), got = sorted(lin.A.eigenvalues());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(std::abs(got[i] - expected[i]), 1e-7 * std::abs(expected[i])) << got[i] << " against " << expected[i];
    EXPECT_LT(got[i].real(), 0) << got[i];
  }
}

}  // namespace
}  // namespace arm_control_test
