// diagrams/hybrid (docs/diagram-format.md#events): the shipped hybrid diagrams against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/diagrams/robotics_diagram_support.hpp"

namespace robotics_diagrams {
namespace {

// hybrid/sample_and_hold.json with simulation.zero_crossing set as given.
DiagramRun run_sample_and_hold(bool zero_crossing) {
  const std::string path = source_path("diagrams/hybrid/sample_and_hold.json");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  Json diagram = Json::parse(text.str());
  diagram["simulation"]["zero_crossing"] = zero_crossing;
  const auto model = blockrun::load_diagram_text(diagram.dump(), path, registry());
  DiagramRun run;
  run.sim = std::make_unique<blockrun::Simulator>(blockrun::compile(*model, registry()));
  run.result = run.sim->run();
  return run;
}

// The held value and its integral at t when sin(pi t) is sampled at the times `at` (increasing).
struct Held {
  double value = 0, area = 0;
};
Held held_at(double t, const std::vector<double>& at) {
  const double pi = std::acos(-1.0);
  Held h;
  for (std::size_t n = 0; n < at.size() && at[n] <= t + 1e-12; ++n) {
    h.value = std::sin(pi * at[n]);
    const double until = n + 1 < at.size() ? std::min(t, at[n + 1]) : t;
    h.area += h.value * std::max(0.0, until - at[n]);
  }
  return h;
}

// Sampled at the rising edges 0.02 + 0.3 n (n = 0..9) under zero crossing; at the grid times
// after them, 0.1 + 0.3 n, without.
TEST(HybridSampleAndHold, SamplesAtTheExactEdgesUnderZeroCrossingAndAtTheGridWithout) {
  const double pi = std::acos(-1.0);
  std::vector<double> edges, late;
  for (int n = 0; n < 10; ++n) {
    edges.push_back(0.02 + 0.3 * n);
    late.push_back(0.1 + 0.3 * n);
  }
  double worst_gap = 0;
  for (bool zero_crossing : {true, false}) {
    SCOPED_TRACE(zero_crossing ? "zero_crossing true" : "zero_crossing false");
    const DiagramRun run = run_sample_and_hold(zero_crossing);
    ASSERT_TRUE(run.result.completed);
    const std::vector<double>& at = zero_crossing ? edges : late;
    const Eigen::MatrixXd samples = run.log("hold.samples");
    ASSERT_EQ(samples.rows(), 10);
    for (int n = 0; n < 10; ++n) {
      EXPECT_NEAR(samples(n, 0), at[n], 1e-14);
      EXPECT_NEAR(samples(n, 1), std::sin(pi * samples(n, 0)), 1e-14);
    }
    const Eigen::MatrixXd log = run.log("log");
    ASSERT_EQ(log.rows(), 31);
    double worst_area = 0;
    for (Eigen::Index k = 0; k < log.rows(); ++k) {
      const double t = log(k, 0);
      const Held h = held_at(t, at);
      EXPECT_NEAR(log(k, 3), h.value, 1e-14) << "t = " << t;
      worst_area = std::max(worst_area, std::abs(log(k, 4) - h.area));
      worst_gap = std::max(worst_gap, std::abs(held_at(t, edges).value - held_at(t, late).value));
    }
    EXPECT_LE(worst_area, 1e-9);
    std::printf("[claim] sample_and_hold, zero_crossing %s: samples at %s, integral of the held value within %.1e of "
                "the closed form (area at 3 s %.6f)\n",
                zero_crossing ? "true" : "false", zero_crossing ? "the edges 0.02 + 0.3 n" : "the grid times 0.1 + 0.3 n",
                worst_area, log(30, 4));
  }
  // Sampling 0.08 s late changes the held value by up to pi * 0.08 = 0.25.
  std::printf("[claim] sample_and_hold: largest difference of the held values at the grid times %.4f\n", worst_gap);
  EXPECT_GT(worst_gap, 0.2);
}

}  // namespace
}  // namespace robotics_diagrams
