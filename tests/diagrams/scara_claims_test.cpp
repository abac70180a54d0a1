// The SCARA project's claims, measured on the shipped diagrams (diagrams/scara). Each test prints
// the figures it measured; diagrams/README.md tabulates them.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "blocks/robotics/robot/kinematics.hpp"
#include "robotics_diagram_support.hpp"

using namespace robotics_diagrams;
namespace rb = blockrun::robot;

namespace {

const rb::Task kXYZPhi = {rb::TaskCoordinate::X, rb::TaskCoordinate::Y, rb::TaskCoordinate::Z, rb::TaskCoordinate::Phi};

// lambda_max(J J^T) of the 4x4 task Jacobian at every logged q: the largest one.
double max_lambda(const Eigen::MatrixXd& q_log) {
  rb::Kinematics kin(load_robot("scara"), kXYZPhi);
  Eigen::MatrixXd J(4, 4);
  double worst = 0;
  for (Eigen::Index r = 0; r < q_log.rows(); ++r) {
    kin.update(q_log.row(r).tail(4).transpose());
    kin.jacobian(J);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J * J.transpose(), Eigen::EigenvaluesOnly);
    worst = std::max(worst, eig.eigenvalues().maxCoeff());
  }
  return worst;
}

const DiagramRun& inverse_run() {
  static const DiagramRun run = run_diagram("scara/jacobian_inverse.json");
  return run;
}
const DiagramRun& transpose_run() {
  static const DiagramRun run = run_diagram("scara/jacobian_transpose.json");
  return run;
}

}  // namespace

TEST(ScaraPart1, JacobianInverseTracksBelow1e6AfterHalfASecond) {
  const DiagramRun& run = inverse_run();
  ASSERT_TRUE(run.result.completed);
  const Eigen::MatrixXd e = run.log("log_error");
  ASSERT_EQ(e.rows(), 5001);
  const double worst = max_norm_after(e, 0.5);
  std::printf("[claim] J^-1: max |e| for t >= 0.5 s = %.3e, rms = %.3e, |e(0)| = %.3e\n", worst, rms_after(e, 0.5),
              e.row(0).tail(4).norm());
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(e.row(0).tail(4).norm(), 1e-9) << "q0 is not the inverse kinematics of xd(0)";
}

TEST(ScaraPart1, JacobianTransposeErrorIsAtLeast1000TimesLarger) {
  const double inverse = max_norm_after(inverse_run().log("log_error"), 0.5);
  const Eigen::MatrixXd e = transpose_run().log("log_error");
  ASSERT_TRUE(transpose_run().result.completed);
  const double transpose = max_norm_after(e, 0.5);
  const double rms_ratio = rms_after(e, 0.5) / rms_after(inverse_run().log("log_error"), 0.5);
  std::printf("[claim] J^T: max |e| for t >= 0.5 s = %.3e; ratio J^T / J^-1: max %.3e, rms %.3e\n", transpose,
              transpose / inverse, rms_ratio);
  EXPECT_GT(transpose, 1000 * inverse);
  EXPECT_LT(transpose, 0.05) << "J^T should still track (stable, bounded error)";
}

TEST(ScaraPart1, JacobianTransposeGainIsInsideForwardEulersBound) {
  const DiagramRun& run = transpose_run();
  const double K = 250, dt = run.dt();
  const double lambda_run = max_lambda(run.log("log_q"));
  const double lambda_path = max_lambda(inverse_run().log("log_q"));  // on the desired path
  std::printf("[claim] J^T: lambda_max(J J^T) = %.4f along the run (%.4f on the path); dt*K*lambda_max = %.4f, "
              "margin x%.2f to the bound 2\n",
              lambda_run, lambda_path, dt * K * lambda_run, 2 / (dt * K * lambda_run));
  EXPECT_LT(dt * K * lambda_run, 2.0);
  EXPECT_LT(dt * K * lambda_path, 2.0);
  // And K = 250 is what the diagram says.
  std::ifstream file(source_path("diagrams/scara/jacobian_transpose.json"));
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(Json::parse(text.str())["parameters"]["K"].get<double>(), K);
}

TEST(ScaraPart1, TrajectoryStaysInsideTheLimitsAndAwayFromTheSingularity) {
  const auto robot = load_robot("scara");
  for (const DiagramRun* run : {&inverse_run(), &transpose_run()}) {
    const Eigen::MatrixXd q = run->log("log_q");
    const double margin = limit_margin(q, robot);
    double min_sin = 1;
    for (Eigen::Index r = 0; r < q.rows(); ++r) min_sin = std::min(min_sin, std::abs(std::sin(q(r, 2))));
    std::printf("[claim] trajectory: smallest distance to a joint limit %.4f, smallest |sin theta2| %.4f\n", margin,
                min_sin);
    EXPECT_GT(margin, 0.05);
    EXPECT_GT(min_sin, 0.5);  // the SCARA is singular at theta2 = 0 (and pi)
  }
}

TEST(ScaraPart1, TrajectoryVelocityColumnsAreThePositionsDerivative) {
  // data/circle.csv: central differences of x, y, z, phi against xdot ... phidot.
  std::ifstream file(source_path("diagrams/scara/data/circle.csv"));
  std::string line;
  std::getline(file, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(file, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 2501u);
  double worst = 0;
  for (std::size_t r = 1; r + 1 < rows.size(); ++r)
    for (int c = 1; c <= 4; ++c) {
      const double central = (rows[r + 1][c] - rows[r - 1][c]) / (rows[r + 1][0] - rows[r - 1][0]);
      worst = std::max(worst, std::abs(central - rows[r][c + 4]));
    }
  EXPECT_LT(worst, 1e-5);
}

// ---- Part 2 ----------------------------------------------------------------------------------

namespace {

struct Part2 {
  double error_on, error_off;        // max |e| after 0.5 s, k0 > 0 and k0 = 0
  double distance_on, distance_off;  // mean |q_i - qbar_i| / range
  double w_on, w_off;                // mean w(q)
  double q4_start, q4_end_on, q4_end_off;
  double arm_difference;             // max |q1..3 (k0) - q1..3 (k0 = 0)|
};

Part2 measure(const std::string& diagram) {
  const DiagramRun on = run_diagram(diagram);
  const DiagramRun off = run_diagram(diagram, {{"k0", 0}});
  EXPECT_TRUE(on.result.completed && off.result.completed);
  const auto robot = load_robot("scara");
  const Eigen::MatrixXd q_on = on.log("log_q"), q_off = off.log("log_q");
  Part2 p;
  p.error_on = max_norm_after(on.log("log_error"), 0.5);
  p.error_off = max_norm_after(off.log("log_error"), 0.5);
  p.distance_on = mean_distance_from_middle(q_on, robot);
  p.distance_off = mean_distance_from_middle(q_off, robot);
  p.w_on = column_mean(on.log("log_w"), 1);
  p.w_off = column_mean(off.log("log_w"), 1);
  p.q4_start = q_on(0, 4);
  p.q4_end_on = q_on(q_on.rows() - 1, 4);
  p.q4_end_off = q_off(q_off.rows() - 1, 4);
  p.arm_difference = (q_on.middleCols(1, 3) - q_off.middleCols(1, 3)).cwiseAbs().maxCoeff();
  EXPECT_GT(limit_margin(q_on, robot), 0);
  EXPECT_GT(limit_margin(q_off, robot), 0);
  std::printf("[claim] %s: max |e| after 0.5 s %.3e (k0 = 0: %.3e); mean |q - qbar|/range %.4f (k0 = 0: %.4f); "
              "mean w %.5f (k0 = 0: %.5f); q4 %.3f -> %.3e (k0 = 0: %.3f); |q1..3 difference| %.2e\n",
              diagram.c_str(), p.error_on, p.error_off, p.distance_on, p.distance_off, p.w_on, p.w_off, p.q4_start,
              p.q4_end_on, p.q4_end_off, p.arm_difference);
  return p;
}

void expect_part2(const Part2& p) {
  EXPECT_LT(p.error_on, 1e-6);              // the task is not disturbed
  EXPECT_LT(p.distance_on, p.distance_off);  // closer to the middle of the ranges
  EXPECT_GT(p.w_on, p.w_off);                // w (higher is better) raised
  EXPECT_LT(std::abs(p.q4_end_on), 0.01 * std::abs(p.q4_start));  // the wrist reached its middle
  EXPECT_NEAR(p.q4_end_off, p.q4_start, 1e-9);  // k0 = 0: nothing moves it
  EXPECT_LT(p.arm_difference, 1e-9);  // phi relaxed: theta4 is the only redundant joint
}

}  // namespace

TEST(ScaraPart2, NullSpaceMovesTheWristToTheMiddleFromAbove) {
  expect_part2(measure("scara/pseudo_inverse_wrist_high.json"));
}

TEST(ScaraPart2, NullSpaceMovesTheWristToTheMiddleFromBelow) {
  expect_part2(measure("scara/pseudo_inverse_wrist_low.json"));
}
