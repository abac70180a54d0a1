// The hybrid diagrams (diagrams/hybrid/): what diagrams/README.md claims, measured against the
// closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "robotics_diagram_support.hpp"

namespace robotics_diagrams {
namespace {

constexpr double kH0 = 10, kE = 0.8, kG = 9.81;

DiagramRun run_until(const std::string& relative, double t_final, std::vector<std::pair<std::string, Json>> overrides = {}) {
  const auto model = blockrun::load_diagram(source_path("diagrams/" + relative), registry());
  blockrun::CompileOptions options;
  options.overrides = std::move(overrides);
  options.t_final = t_final;
  DiagramRun run;
  run.sim = std::make_unique<blockrun::Simulator>(blockrun::compile(*model, registry(), options));
  run.result = run.sim->run();
  return run;
}

// The impact times: t_1 = sqrt(2 h0/g), t_(k+1) = t_k + 2 e^k v_1/g, v_1 = sqrt(2 g h0).
std::vector<double> impacts(int count) {
  const double v1 = std::sqrt(2 * kG * kH0);
  std::vector<double> t = {std::sqrt(2 * kH0 / kG)};
  for (int k = 1; k < count; ++k) t.push_back(t.back() + 2 * std::pow(kE, k) * v1 / kG);
  return t;
}

std::vector<double> resets_of(const blockrun::RunResult& r) {
  std::vector<double> t;
  for (const blockrun::Event& e : r.events)
    if (e.block == "v" && e.event == "reset") {
      EXPECT_EQ(e.detail, "reset falling");
      t.push_back(e.t);
    }
  return t;
}

TEST(BouncingBall, EveryImpactIsLocatedAtItsClosedFormTime) {
  const DiagramRun run = run_until("hybrid/bouncing_ball.json", 12);
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  const std::vector<double> located = resets_of(run.result);
  const std::vector<double> exact = impacts(40);
  int count = 0;
  for (double t : exact) count += t <= 12 ? 1 : 0;
  ASSERT_EQ(static_cast<int>(located.size()), count);  // 12 impacts before t = 12 s
  double worst = 0;
  for (std::size_t k = 0; k < located.size(); ++k) worst = std::max(worst, std::abs(located[k] - exact[k]) / exact[k]);
  std::cout << "[claim] bouncing ball: " << located.size() << " impacts to t = 12 s, largest relative error of an impact time "
            << worst << "\n";
  EXPECT_LE(worst, 1e-9);
}

TEST(BouncingBall, GridTimePositionsFollowTheParabolas) {
  const DiagramRun run = run_until("hybrid/bouncing_ball.json", 12);
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  const Eigen::MatrixXd log = run.log("log");  // t, x, v
  const std::vector<double> t_impact = impacts(40);
  const double v1 = std::sqrt(2 * kG * kH0);
  double worst_x = 0, worst_v = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r) {
    const double t = log(r, 0);
    double x, v;
    if (t < t_impact[0]) {
      x = kH0 - kG * t * t / 2;
      v = -kG * t;
    } else {
      std::size_t k = 0;
      while (k + 1 < t_impact.size() && t_impact[k + 1] <= t) ++k;
      const double s = t - t_impact[k], up = std::pow(kE, static_cast<double>(k + 1)) * v1;
      x = up * s - kG * s * s / 2;
      v = up - kG * s;
    }
    worst_x = std::max(worst_x, std::abs(log(r, 1) - x));
    worst_v = std::max(worst_v, std::abs(log(r, 2) - v));
  }
  std::cout << "[claim] bouncing ball: grid-time positions within " << worst_x << " m, velocities within " << worst_v
            << " m/s of the closed form\n";
  EXPECT_LE(worst_x, 1e-6);
  EXPECT_LE(worst_v, 1e-6);
  EXPECT_EQ(log(0, 2), 0.0);  // dropped from rest: x0 = -e * (the state at t_start, 0)
}

TEST(BouncingBall, AtTheAccumulationPointTheChatteringLimitStopsIt) {
  const DiagramRun run = run_until("hybrid/bouncing_ball.json", 15);
  ASSERT_TRUE(run.result.failure.has_value());
  const blockrun::Error& e = *run.result.failure;
  const std::string what = e.what();
  std::cout << "[claim] bouncing ball to 15 s: " << what << "\n";
  EXPECT_EQ(e.kind(), blockrun::Error::Kind::RunFailed);
  EXPECT_EQ(e.where().block, "v");
  EXPECT_NE(what.find("more than 10 events in a row"), std::string::npos) << what;
  EXPECT_NE(what.find("simulation.max_consecutive_events"), std::string::npos) << what;
  const double t_accumulation = std::sqrt(2 * kH0 / kG) * (1 + kE) / (1 - kE);  // 12.850588...
  const std::vector<double> located = resets_of(run.result);
  ASSERT_FALSE(located.empty());
  EXPECT_NEAR(located.back(), t_accumulation, 1e-7);
  EXPECT_NE(what.find("t = 12.8505881"), std::string::npos) << what;
  // Up to there every logged value is finite and the ball never below the floor.
  const Eigen::MatrixXd log = run.log("log");
  EXPECT_TRUE(log.allFinite());
  EXPECT_GE(log.col(1).minCoeff(), 0.0);
}

// Joint 2 follows q2_d = (pi/2)(3 s^2 - 2 s^3), s = t/2, until it reaches the stop 1.2 rad.
TEST(ArmHardStop, TheTimeTheJointReachesItsStopIsLocated) {
  const DiagramRun run = run_diagram("hybrid/arm_hard_stop.json");
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  const double target = 1.2 / (M_PI / 2);
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double m = (lo + hi) / 2;
    (3 * m * m - 2 * m * m * m < target ? lo : hi) = m;
  }
  const double t_stop = 2 * lo;  // 1.36862...
  ASSERT_EQ(run.result.events.size(), 1u);
  const blockrun::Event& e = run.result.events[0];
  EXPECT_EQ(e.block, "q");
  EXPECT_EQ(e.event, "crossing");
  EXPECT_EQ(e.detail, "x(2) - upper rising");
  std::cout << "[claim] arm against a hard stop: joint 2 reaches 1.2 rad at t = " << e.t << " s (closed form " << t_stop
            << ", off by " << std::abs(e.t - t_stop) << " s)\n";
  EXPECT_NEAR(e.t, t_stop, 1e-9);
  const Eigen::MatrixXd q = run.log("log_q"), qd = run.log("log_q_desired");
  double before = 0, joint1 = 0, after = 0;
  for (Eigen::Index r = 0; r < q.rows(); ++r) {
    joint1 = std::max(joint1, std::abs(q(r, 1) - qd(r, 1)));
    if (q(r, 0) < t_stop) before = std::max(before, std::abs(q(r, 2) - qd(r, 2)));
    else after = std::max(after, std::abs(q(r, 2) - 1.2));
  }
  EXPECT_LT(before, 1e-9);  // on its trajectory until the stop
  EXPECT_LT(joint1, 1e-9);  // joint 1 undisturbed: the controller's model is the plant's
  EXPECT_EQ(after, 0.0);    // held exactly at the stop
}

}  // namespace
}  // namespace robotics_diagrams
