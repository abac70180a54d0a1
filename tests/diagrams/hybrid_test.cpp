// The hybrid diagrams (diagrams/hybrid/): blocks with modes under zero crossing
// (docs/diagram-format.md#events), their located events and logs against closed forms, as
// diagrams/README.md says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/diagrams/robotics_diagram_support.hpp"
#include "tests/support/support.hpp"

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

using namespace robotics_diagrams;

namespace {

// diagrams/hybrid/<name> with simulation.zero_crossing set as asked, logs in memory or under `out`.
struct HybridRun {
  std::unique_ptr<blockrun::Simulator> sim;
  blockrun::RunResult result;
};
HybridRun run_hybrid(const std::string& name, bool zero_crossing, const std::optional<std::filesystem::path>& out = {}) {
  const std::string path = source_path("diagrams/hybrid/" + name);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  Json json = Json::parse(text.str());
  json["simulation"]["zero_crossing"] = zero_crossing;
  HybridRun run;
  run.sim = std::make_unique<blockrun::Simulator>(
      blockrun::compile(*blockrun::load_diagram_text(json.dump(), path, registry()), registry()));
  blockrun::RunOptions options;
  options.out_dir = out;
  options.keep_logs_in_memory = true;
  run.result = run.sim->run(options);
  return run;
}

}  // namespace

TEST(RelayThermostat, SwitchesWhereTheExponentialPiecesReachTheBand) {
  // T(t) = T_eq + (T_s - T_eq) e^{-(t - t_s)/tau} on each piece, T_eq = 30 C on, 0 C off: from
  // 15 C on until 20.5 C, then off for tau ln(20.5/19.5), on for tau ln(10.5/9.5), ...
  const double tau = 1800, on_eq = 30, hi = 20.5, lo = 19.5;
  std::vector<double> offs = {tau * std::log((on_eq - 15) / (on_eq - hi))}, ons;
  while (offs.back() < 3600) {
    ons.push_back(offs.back() + tau * std::log(hi / lo));
    offs.push_back(ons.back() + tau * std::log((on_eq - lo) / (on_eq - hi)));
  }
  const auto T_exact = [&](double t) {  // the piece that holds t
    double t_s = 0, T_s = 15;
    bool on = true;
    for (std::size_t i = 0; i < offs.size(); ++i) {
      if (t <= offs[i]) break;
      t_s = offs[i], T_s = hi, on = false;
      if (i < ons.size() && t > ons[i]) t_s = ons[i], T_s = lo, on = true;
    }
    const double eq = on ? on_eq : 0.0;
    return eq + (T_s - eq) * std::exp(-(t - t_s) / tau);
  };
  const HybridRun run = run_hybrid("relay_thermostat.json", true);
  ASSERT_TRUE(run.result.completed) << run.result.failure->what();
  std::vector<double> located_on, located_off;
  for (const blockrun::Event& e : run.result.events) {
    EXPECT_EQ(e.block, "thermostat");
    (e.detail.ends_with("rising") ? located_on : located_off).push_back(e.t);
  }
  while (ons.back() > 3600) ons.pop_back();
  while (offs.back() > 3600) offs.pop_back();
  ASSERT_EQ(located_on.size(), ons.size());
  ASSERT_EQ(located_off.size(), offs.size());
  double e_t = 0;
  for (std::size_t i = 0; i < ons.size(); ++i) e_t = std::max(e_t, std::abs(located_on[i] - ons[i]));
  for (std::size_t i = 0; i < offs.size(); ++i) e_t = std::max(e_t, std::abs(located_off[i] - offs[i]));
  const Eigen::MatrixXd log = run.sim->log("log");  // t, T, heater
  double e_T = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r) e_T = std::max(e_T, std::abs(log(r, 1) - T_exact(log(r, 0))));
  std::printf("[claim] relay thermostat: %zu switches located within %.2g s of the closed form (first off at %.6f s), "
              "T at the grid times within %.2g C\n",
              ons.size() + offs.size(), e_t, offs.front(), e_T);
  EXPECT_LT(e_t, 1e-6);
  EXPECT_LT(e_T, 1e-8);
}

TEST(Rectifier, LocatingTheKinksAgainstSteppingOverThem) {
  // x(t) = F(t) - F(0), F(t) = (2m + 1 - cos(theta - m pi))/w, theta = w t + 0.3, m = floor(theta/pi);
  // u crosses 0 at theta = k pi.
  const double w = 2 * std::numbers::pi, phase = 0.3;
  const auto F = [&](double t) {
    const double theta = w * t + phase, m = std::floor(theta / std::numbers::pi);
    return (2 * m + 1 - std::cos(theta - m * std::numbers::pi)) / w;
  };
  double errors[2];
  long evaluations[2];
  for (const bool zero_crossing : {true, false}) {
    blockrun::test::TempDir out;
    const HybridRun run = run_hybrid("rectifier.json", zero_crossing, out.path());
    ASSERT_TRUE(run.result.completed) << run.result.failure->what();
    const Eigen::MatrixXd log = run.sim->log("log");  // t, u, |u|, x
    double e = 0;
    for (Eigen::Index r = 0; r < log.rows(); ++r) e = std::max(e, std::abs(log(r, 3) - (F(log(r, 0)) - F(0))));
    errors[zero_crossing ? 0 : 1] = e;
    evaluations[zero_crossing ? 0 : 1] = run.result.derivative_evaluations;
    if (zero_crossing) {
      ASSERT_EQ(run.result.events.size(), 6u);
      double e_t = 0;
      for (int k = 1; k <= 6; ++k) {
        const blockrun::Event& event = run.result.events[k - 1];
        EXPECT_EQ(event.block, "rectify");
        EXPECT_EQ(event.detail, k % 2 == 1 ? "u falling" : "u rising");
        e_t = std::max(e_t, std::abs(event.t - (k * std::numbers::pi - phase) / w));
      }
      EXPECT_LT(e_t, 1e-8);
      // The same rows in DIR/events.csv.
      const std::string csv = blockrun::test::read_text(out / "events.csv");
      EXPECT_EQ(csv.rfind("t,block,event,detail\n", 0), 0u) << csv;
      EXPECT_NE(csv.find(",rectify,crossing,u falling\n"), std::string::npos) << csv;
      std::printf("[claim] rectifier, zero crossing: 6 kinks located within %.2g s\n", e_t);
    } else {
      EXPECT_TRUE(run.result.events.empty());
      EXPECT_FALSE(std::filesystem::exists(out / "events.csv"));
    }
    if (blockrun::test::have_program("gnuplot")) {
      EXPECT_TRUE(std::filesystem::exists(out / "scope.png"));
    }
  }
  std::printf("[claim] rectifier at rtol 1e-6: max |x - closed form| %.2g with zero crossing (%ld evaluations), "
              "%.2g without (%ld evaluations)\n",
              errors[0], evaluations[0], errors[1], evaluations[1]);
  EXPECT_LT(errors[0], 1e-6);
  EXPECT_LT(errors[0], errors[1]);
}
