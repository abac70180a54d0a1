// Lecture 40's redundant arm: the null-space manipulability gradient raises manipulability while
// the tip tracks the cubic path (diagrams/lecture/planar3_manipulability.json).
#include <gtest/gtest.h>

#include <cstdio>

#include "robotics_diagram_support.hpp"

using namespace robotics_diagrams;

TEST(Planar3Manipulability, NullSpaceTermRaisesManipulabilityAndKeepsTracking) {
  const DiagramRun on = run_diagram("lecture/planar3_manipulability.json");
  const DiagramRun off = run_diagram("lecture/planar3_manipulability.json", {{"k0", 0}});
  const DiagramRun open = run_diagram("lecture/planar3_manipulability.json", {{"K", 0}});
  ASSERT_TRUE(on.result.completed && off.result.completed && open.result.completed);
  const auto robot = load_robot("planar3");
  const Eigen::MatrixXd w_on = on.log("log_w"), w_off = off.log("log_w");
  const double mean_on = column_mean(w_on, 1), mean_off = column_mean(w_off, 1);
  const double min_on = w_on.col(1).minCoeff(), min_off = w_off.col(1).minCoeff();
  const double end_on = w_on(w_on.rows() - 1, 1), end_off = w_off(w_off.rows() - 1, 1);
  const double e_on = max_norm_after(on.log("log_error"), 0), e_off = max_norm_after(off.log("log_error"), 0);
  const double e_open = max_norm_after(open.log("log_error"), 0);
  std::printf("[claim] planar3: mean w %.4f with k0 (k0 = 0: %.4f, +%.1f%%); min w %.4f (%.4f); final w %.4f (%.4f); "
              "max |e| %.2e (k0 = 0: %.2e; open loop K = 0: %.2e); limit margin %.3f (%.3f)\n",
              mean_on, mean_off, 100 * (mean_on / mean_off - 1), min_on, min_off, end_on, end_off, e_on, e_off, e_open,
              limit_margin(on.log("log_q"), robot), limit_margin(off.log("log_q"), robot));
  EXPECT_GT(mean_on, mean_off);
  EXPECT_GT(end_on, end_off);
  EXPECT_GT(limit_margin(on.log("log_q"), robot), 0);
  EXPECT_GT(limit_margin(off.log("log_q"), robot), 0);
  EXPECT_GT(min_on, 0.1);   // away from singularities
  EXPECT_GT(min_off, 0.1);
  EXPECT_LT(e_on, 1e-3);
  EXPECT_LT(e_off, 1e-3);
  EXPECT_LT(e_open, 1e-2);  // the lecture's open loop drifts, but little
  // The path: the tip starts where the arm is and ends at x_end.
  const Eigen::MatrixXd x = on.log("log_x");
  EXPECT_LT(on.log("log_error").row(0).tail(2).norm(), 1e-12);
  EXPECT_NEAR(x(x.rows() - 1, 1), 0.6, 1e-3);
  EXPECT_NEAR(x(x.rows() - 1, 2), 1.6, 1e-3);
}
