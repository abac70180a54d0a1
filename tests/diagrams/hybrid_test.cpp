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

#include "robotics_diagram_support.hpp"
#include "tests/support/support.hpp"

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
