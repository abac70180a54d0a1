// Switch and RelationalOperator under zero crossing (docs/diagram-format.md#events): whole
// diagrams run under ode45 and cvode, the located crossings and the integral of the output
// against hand-worked closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/blocks/modes_test_support.hpp"

using namespace blockrun;
using namespace blockrun::modes_test;

TEST(SwitchModes, OnASinesSignItsIntegralIsTheTriangleWave) {
  // y = sin(3t) >= 0 ? 1 : -1; from t0 = 0.05 (where the sine is not 0) x(t) = F(t) - F(t0) with
  // F(t) = t - m pi/3 for m = floor(3t/pi) even, (m + 1) pi/3 - t for m odd; the control crosses
  // its threshold at k pi/3, falling for odd k, rising for even k.
  const double w = 3, t0 = 0.05, half = kPi / w;
  const auto F = [half](double t) {
    const double m = std::floor(t / half);
    return std::fmod(m, 2) == 0 ? t - m * half : (m + 1) * half - t;
  };
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(
        R"({"name": "plus", "type": "Constant", "params": {"value": 1}},
           {"name": "minus", "type": "Constant", "params": {"value": -1}},
           {"name": "u", "type": "Sine", "params": {"frequency": 3}},
           {"name": "sw", "type": "Switch"},
           {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "plus", "to": "sw.in1"}, {"from": "u", "to": "sw.in2"}, {"from": "minus", "to": "sw.in3"},
           {"from": "sw", "to": "x"}, {"from": "x", "to": "log"})",
        simulation(solver, t0, 5));
    ASSERT_EQ(run.events.size(), 4u) << solver;
    for (std::size_t i = 0; i < run.events.size(); ++i)
      EXPECT_EQ(run.events[i].detail, i % 2 == 0 ? "u2 - threshold falling" : "u2 - threshold rising");
    const double e_times = std::max(time_error(run, "sw", "u2 - threshold falling", {half, 3 * half}),
                                    time_error(run, "sw", "u2 - threshold rising", {2 * half, 4 * half}));
    const double e_x = value_error(run, [&](double t) { return F(t) - F(t0); });
    print_measured(std::string("Switch on sign(sin 3t) integrated, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

TEST(SwitchModes, NonZeroCriterionWatchesTheControlItself) {
  // `u2 ~= 0` on u2 = t - 0.42: one crossing, rising, named "u2"; the switch passes in1 on both
  // sides of it, so nothing else changes.
  const ModesRun run = run_modes(
      R"({"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "zero", "type": "Constant", "params": {"value": 0}},
         {"name": "u", "type": "Ramp", "params": {"initial": -0.42}},
         {"name": "sw", "type": "Switch", "params": {"criterion": "u2 ~= 0"}},
         {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "one", "to": "sw.in1"}, {"from": "u", "to": "sw.in2"}, {"from": "zero", "to": "sw.in3"},
         {"from": "sw", "to": "x"}, {"from": "x", "to": "log"})",
      simulation("ode45", 0, 1));
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].detail, "u2 rising");
  EXPECT_NEAR(run.events[0].t, 0.42, 1e-12);
  EXPECT_NEAR(run.log(run.log.rows() - 1, 1), 1.0, 1e-12);
}

TEST(RelationalOperatorModes, TheTimeASineSpendsAboveALevel) {
  // y = sin(2t) > 0.5: 1 on [(pi/6 + 2 pi j)/2, (5 pi/6 + 2 pi j)/2]; x(t) = the time spent there.
  const double w = 2;
  std::vector<double> rises, falls;
  for (int j = 0; j < 3; ++j) {
    rises.push_back((kPi / 6 + 2 * kPi * j) / w);
    falls.push_back((5 * kPi / 6 + 2 * kPi * j) / w);
  }
  const auto x_exact = [&](double t) {
    double sum = 0;
    for (int j = 0; j < 3; ++j) sum += std::clamp(t, rises[j], falls[j]) - rises[j];
    return sum;
  };
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(
        R"({"name": "u", "type": "Sine", "params": {"frequency": 2}},
           {"name": "level", "type": "Constant", "params": {"value": 0.5}},
           {"name": "above", "type": "RelationalOperator", "params": {"operator": ">"}},
           {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "u", "to": "above.in1"}, {"from": "level", "to": "above.in2"}, {"from": "above", "to": "x"},
           {"from": "x", "to": "log"})",
        simulation(solver, 0, 8));
    ASSERT_EQ(run.events.size(), 6u) << solver;
    const double e_times = std::max(time_error(run, "above", "u1 - u2 rising", rises),
                                    time_error(run, "above", "u1 - u2 falling", falls));
    const double e_x = value_error(run, x_exact);
    print_measured(std::string("sin(2t) > 0.5 integrated, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}
