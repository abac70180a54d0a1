// The continuous-time diagrams (diagrams/dynamics/computed_torque_{continuous,digital}.json,
// diagrams/control/dc_motor_pi.json): what diagrams/README.md claims, measured.
#include <gtest/gtest.h>

#include <iostream>

#include "robotics_diagram_support.hpp"

namespace robotics_diagrams {
namespace {

double max_abs(const Eigen::MatrixXd& log) { return log.rightCols(log.cols() - 1).cwiseAbs().maxCoeff(); }

TEST(ContinuousDiagrams, ComputedTorqueOnAContinuousPlantHasOnlyTheSolversError) {
  // With the exact model, e'' + Kv e' + Kp e = 0 from e(0) = e'(0) = 0: e stays 0.
  const DiagramRun run = run_diagram("dynamics/computed_torque_continuous.json");
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  const double e = max_abs(run.log("log_error"));
  std::cout << "[claim] continuous computed torque, ode45 rtol 1e-10: max |e| = " << e << " rad, "
            << run.result.derivative_evaluations << " evaluations\n";
  EXPECT_LT(e, 1e-10);
}

TEST(ContinuousDiagrams, ADigitalControllerCostsWhatItsPeriodCosts) {
  double errors[2];
  int i = 0;
  for (double period : {0.001, 0.01}) {
    const DiagramRun run = run_diagram("dynamics/computed_torque_digital.json", {{"controller_period", period}});
    ASSERT_TRUE(run.result.completed) << run.result.failure->what();
    errors[i++] = max_abs(run.log("log_error"));
    std::cout << "[claim] digital computed torque every " << period << " s: max |e| = " << errors[i - 1] << " rad\n";
  }
  EXPECT_GT(errors[0], 1e-5);  // a held torque is not the continuous law
  EXPECT_LT(errors[0], 1e-3);
  EXPECT_GT(errors[1], 5 * errors[0]);  // ten times the period, about ten times the error
}

TEST(ContinuousDiagrams, DcMotorStepResponseUnderDigitalPi) {
  const DiagramRun run = run_diagram("control/dc_motor_pi.json");
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  const Eigen::MatrixXd log = run.log("scope_speed");  // t, reference, omega
  const double peak = log.col(2).maxCoeff();
  double settled = 0;
  for (Eigen::Index r = log.rows() - 1; r >= 0; --r)
    if (std::abs(log(r, 2) - 1) > 0.02) {
      settled = log(r, 0);
      break;
    }
  std::cout << "[claim] DC motor: overshoot " << (peak - 1) * 100 << " %, within 2 % after t = " << settled
            << " s, omega(3 s) = " << log(log.rows() - 1, 2) << "\n";
  EXPECT_EQ(log(0, 2), 0.0);
  EXPECT_GT(peak, 1.2);
  EXPECT_LT(peak, 1.5);
  EXPECT_LT(settled, 1.5);
  EXPECT_NEAR(log(log.rows() - 1, 2), 1.0, 1e-4);  // the integrator removes the steady-state error
}

}  // namespace
}  // namespace robotics_diagrams
