// The math blocks that watch zero-crossing functions (docs/diagram-format.md#events): Saturation,
// DeadZone, MathFunction abs, MinMax and Relay, each in a whole diagram run under ode45 and cvode
// with zero crossing, against hand-worked closed forms: the located crossing times (events) and
// the integral of the block's output at the grid times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/blocks/modes_test_support.hpp"

using namespace blockrun;
using namespace blockrun::testing;
using namespace blockrun::modes_test;

// (Named namespaces: the test files of one program are compiled in unity batches.)
namespace math_modes {

// sat(sin(w t)) between lower -0.5 and upper 0.8, with w = 2.
constexpr double kW = 2, kUpper = 0.8, kLower = -0.5;

// The times in [t0, t1] where sin(w t) crosses `level`, rising and falling.
std::vector<double> sine_crossings(double level, double w, double t0, double t1, bool rising) {
  std::vector<double> times;
  const double first = rising ? std::asin(level) : kPi - std::asin(level);
  for (int j = -1; j < 100; ++j) {
    const double t = (first + 2 * kPi * j) / w;
    if (t > t0 && t <= t1) times.push_back(t);
  }
  return times;
}

// The integral over [t0, t] of sat(sin(w s)), piece by piece between the crossings of the limits.
double saturated_sine_integral(double t0, double t) {
  std::vector<double> cuts = {t0, t};
  for (double level : {kUpper, kLower})
    for (bool rising : {true, false})
      for (double c : sine_crossings(level, kW, t0, t, rising)) cuts.push_back(c);
  std::sort(cuts.begin(), cuts.end());
  double sum = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1], mid = std::sin(kW * (a + b) / 2);
    sum += mid > kUpper ? kUpper * (b - a) : mid < kLower ? kLower * (b - a) : (std::cos(kW * a) - std::cos(kW * b)) / kW;
  }
  return sum;
}

const char* kSaturatedSine = R"({"name": "u", "type": "Sine", "params": {"frequency": 2}},
    {"name": "sat", "type": "Saturation", "params": {"lower": -0.5, "upper": 0.8}},
    {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})";
const char* kSaturatedSineLinks = R"({"from": "u", "to": "sat"}, {"from": "sat", "to": "x"}, {"from": "x", "to": "log"})";

}  // namespace math_modes

using namespace math_modes;

TEST(SaturationModes, ASineHeldInsideItsLimitsIntegratesToTheClosedForm) {
  for (const char* solver : {"ode45", "cvode"}) {
    // From t = 0.05: the sine is not 0 where the run starts (a function that starts at 0 is a
    // crossing as it leaves it).
    const ModesRun run = run_modes(kSaturatedSine, kSaturatedSineLinks, simulation(solver, 0.05, 6.05));
    const double t1 = 6.05;
    const auto up_rise = sine_crossings(kUpper, kW, 0.05, t1, true), up_fall = sine_crossings(kUpper, kW, 0.05, t1, false);
    const auto lo_rise = sine_crossings(kLower, kW, 0.05, t1, true), lo_fall = sine_crossings(kLower, kW, 0.05, t1, false);
    const double e_times = std::max({time_error(run, "sat", "u - upper rising", up_rise),
                                     time_error(run, "sat", "u - upper falling", up_fall),
                                     time_error(run, "sat", "u - lower rising", lo_rise),
                                     time_error(run, "sat", "u - lower falling", lo_fall)});
    EXPECT_EQ(run.events.size(), up_rise.size() + up_fall.size() + lo_rise.size() + lo_fall.size()) << solver;
    const double e_x = value_error(run, [&](double t) { return saturated_sine_integral(0.05, t); });
    print_measured(std::string("Saturation of sin(2t) in [-0.5, 0.8], ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

TEST(SaturationModes, WithoutZeroCrossingTheRunIsTheOneBeforeModes) {
  // zero_crossing false: section 3.1 exactly, bit for bit the values blockrun gave before the
  // blocks had modes (commit 449ad6b: the same diagram, its log.csv's 17 digits).
  const ModesRun run = run_modes(kSaturatedSine, kSaturatedSineLinks, simulation("ode45", 0.05, 6.05, false));
  EXPECT_TRUE(run.events.empty());
  ASSERT_EQ(run.log.rows(), 61);
  const int rows[] = {10, 25, 40, 60};
  const double before[] = {0.66658399556736814, 0.48661353002262958, 0.81053738633710748, 0.56535406272332622};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(run.log(rows[i], 1), before[i]) << "row " << rows[i];
}

TEST(SaturationModes, VectorLimitsWatchEachElementAndNameIt) {
  // u = [t - 0.3, 0.6 - t] under no lower limit and upper [0.23, 0.15]: element 2 comes down
  // through its limit at 0.45, element 1 rises through its own at 0.53.
  const ModesRun run = run_modes(
      R"({"name": "u", "type": "Ramp", "params": {"slope": [1, -1], "initial": [-0.3, 0.6]}},
         {"name": "sat", "type": "Saturation", "params": {"upper": [0.23, 0.15]}},
         {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "sat"}, {"from": "sat", "to": "x"}, {"from": "x", "to": "log"})",
      simulation("ode45", 0, 1));
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[0].detail, "u(2) - upper falling");
  EXPECT_EQ(run.events[1].detail, "u(1) - upper rising");
  EXPECT_NEAR(run.events[0].t, 0.45, 1e-12);
  EXPECT_NEAR(run.events[1].t, 0.53, 1e-12);
  // x1(1) = int_0^0.53 (s - 0.3) ds + 0.23*0.47; x2(1) = 0.15*0.45 + int_0.45^1 (0.6 - s) ds.
  const Eigen::Index last = run.log.rows() - 1;
  EXPECT_NEAR(run.log(last, 1), 0.53 * 0.53 / 2 - 0.3 * 0.53 + 0.23 * 0.47, 1e-12);
  EXPECT_NEAR(run.log(last, 2), 0.15 * 0.45 + (0.6 - 0.5) - (0.6 * 0.45 - 0.45 * 0.45 / 2), 1e-12);
}

TEST(DeadZoneModes, ARampThroughTheZoneIntegratesToTheClosedForm) {
  // u = [1.37 t - 1, 0.2 - 0.9 t] through the zone [-0.5, 0.4]: element 1 leaves below at
  // t1 = 0.5/1.37 rising, leaves above at t2 = 1.4/1.37; element 2 leaves below at 0.7/0.9.
  const double s1 = 1.37, t1 = 0.5 / s1, t2 = 1.4 / s1, t3 = 0.7 / 0.9;
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(
        R"({"name": "u", "type": "Ramp", "params": {"slope": [1.37, -0.9], "initial": [-1, 0.2]}},
           {"name": "dz", "type": "DeadZone", "params": {"start": -0.5, "end": 0.4}},
           {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "u", "to": "dz"}, {"from": "dz", "to": "x"}, {"from": "x", "to": "log"})",
        simulation(solver, 0, 2));
    ASSERT_EQ(run.events.size(), 3u) << solver;
    const double e_times = std::max({time_error(run, "dz", "u(1) - start rising", {t1}),
                                     time_error(run, "dz", "u(1) - end rising", {t2}),
                                     time_error(run, "dz", "u(2) - start falling", {t3})});
    double e_x = 0;
    for (Eigen::Index r = 0; r < run.log.rows(); ++r) {
      const double t = run.log(r, 0);
      // x1: int of 1.37 (s - t1) until t1, 0 inside, 1.37 (s - t2) after t2.
      const double x1 = t <= t1   ? s1 / 2 * ((t - t1) * (t - t1) - t1 * t1)
                        : t <= t2 ? -s1 / 2 * t1 * t1
                                  : -s1 / 2 * t1 * t1 + s1 / 2 * (t - t2) * (t - t2);
      const double x2 = t <= t3 ? 0.0 : -0.9 / 2 * (t - t3) * (t - t3);  // 0.2 - 0.9 s + 0.5 = -0.9 (s - t3)
      e_x = std::max({e_x, std::abs(run.log(r, 1) - x1), std::abs(run.log(r, 2) - x2)});
    }
    print_measured(std::string("DeadZone of two ramps, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

TEST(AbsModes, TheIntegralOfARectifiedSineAndItsCrossingRows) {
  // x(t) = int_t0^t |sin(3 s)| ds = F(t) - F(t0), F(t) = (2m + 1 - cos(3t - m pi))/3, m = floor(3t/pi);
  // u crosses 0 at k pi/3: falling for odd k, rising for even k.
  const double w = 3, t0 = 0.05;
  const auto F = [w](double t) {
    const double m = std::floor(w * t / kPi);
    return (2 * m + 1 - std::cos(w * t - m * kPi)) / w;
  };
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(
        R"({"name": "u", "type": "Sine", "params": {"frequency": 3}},
           {"name": "abs", "type": "MathFunction", "params": {"function": "abs"}},
           {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "u", "to": "abs"}, {"from": "abs", "to": "x"}, {"from": "x", "to": "log"})",
        simulation(solver, t0, 4));
    ASSERT_EQ(run.events.size(), 3u) << solver;
    for (int k = 1; k <= 3; ++k) {
      const Event& e = run.events[k - 1];
      EXPECT_EQ(e.block, "abs");
      EXPECT_EQ(e.event, "crossing");
      EXPECT_EQ(e.detail, k % 2 == 1 ? "u falling" : "u rising");
    }
    const double e_times = std::max(time_error(run, "abs", "u falling", {kPi / w, 3 * kPi / w}),
                                    time_error(run, "abs", "u rising", {2 * kPi / w}));
    const double e_x = value_error(run, [&](double t) { return F(t) - F(t0); });
    print_measured(std::string("abs(sin 3t) integrated, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

TEST(AbsModes, OtherFunctionsWatchNothing) {
  const ModesRun run = run_modes(
      R"({"name": "u", "type": "Sine", "params": {"frequency": 3}},
         {"name": "sq", "type": "MathFunction", "params": {"function": "square"}},
         {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "sq"}, {"from": "sq", "to": "x"}, {"from": "x", "to": "log"})", simulation("ode45", 0.05, 4));
  EXPECT_TRUE(run.events.empty());
}

TEST(MinMaxModes, TheMaxOfASineAndAConstantSwitchesWhereTheyMeet) {
  // y = max(sin 2t, 0.3): u1 takes over where sin 2t rises through 0.3 (the function "max - u1"
  // falls through 0), u2 takes over again where it falls through 0.3 ("max - u2" falls).
  const double w = 2, c = 0.3;
  const auto takes_over = sine_crossings(c, w, 0, 7, true), gives_back = sine_crossings(c, w, 0, 7, false);
  const auto integral = [&](double t) {  // int_0^t max(sin 2s, 0.3) ds, piece by piece
    std::vector<double> cuts = {0, t};
    for (double x : takes_over) if (x < t) cuts.push_back(x);
    for (double x : gives_back) if (x < t) cuts.push_back(x);
    std::sort(cuts.begin(), cuts.end());
    double sum = 0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double a = cuts[i], b = cuts[i + 1];
      sum += std::sin(w * (a + b) / 2) > c ? (std::cos(w * a) - std::cos(w * b)) / w : c * (b - a);
    }
    return sum;
  };
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(
        R"({"name": "u", "type": "Sine", "params": {"frequency": 2}}, {"name": "c", "type": "Constant", "params": {"value": 0.3}},
           {"name": "mm", "type": "MinMax", "params": {"function": "max", "inputs": 2}},
           {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "u", "to": "mm.in1"}, {"from": "c", "to": "mm.in2"}, {"from": "mm", "to": "x"}, {"from": "x", "to": "log"})",
        simulation(solver, 0, 7));
    EXPECT_EQ(run.events.size(), takes_over.size() + gives_back.size()) << solver;
    const double e_times = std::max(time_error(run, "mm", "max - u1 falling", takes_over),
                                    time_error(run, "mm", "max - u2 falling", gives_back));
    const double e_x = value_error(run, integral);
    print_measured(std::string("max(sin 2t, 0.3) integrated, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

namespace math_modes {
// The relay oscillator: x' = relay(x), the relay on at x >= 0.57 (output -2), off at x <= -0.3
// (output 1), from x(0) = 0 and off: x rises at 1 to 0.57 (t = 0.57), falls at 2 to -0.3 (0.435 s
// later), rises at 1 to 0.57 (0.87 s later), ... a period of 1.305 s; no switch on the grid.
const char* kRelayOscillator = R"({"name": "relay", "type": "Relay",
      "params": {"on_point": 0.57, "off_point": -0.3, "on_value": -2, "off_value": 1}},
    {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})";
const char* kRelayOscillatorLinks = R"({"from": "x", "to": ["relay", "log"]}, {"from": "relay", "to": "x"})";
}  // namespace math_modes

TEST(RelayModes, AnOscillatorSwitchesAtTheClosedFormTimes) {
  std::vector<double> ons, offs;
  for (int j = 0; j < 4; ++j) {
    ons.push_back(0.57 + 1.305 * j);
    offs.push_back(1.005 + 1.305 * j);
  }
  const auto x_exact = [](double t) {  // the triangle wave between the switching times
    if (t <= 0.57) return t;
    const double s = std::fmod(t - 0.57, 1.305);
    return s <= 0.435 ? 0.57 - 2 * s : -0.3 + (s - 0.435);
  };
  for (const char* solver : {"ode45", "cvode"}) {
    const ModesRun run = run_modes(kRelayOscillator, kRelayOscillatorLinks, simulation(solver, 0, 5));
    ASSERT_EQ(run.events.size(), 8u) << solver;
    for (std::size_t i = 0; i < run.events.size(); ++i)
      EXPECT_EQ(run.events[i].detail, std::string("u - on_point/off_point ") + (i % 2 == 0 ? "rising" : "falling"));
    const double e_times = std::max(time_error(run, "relay", "u - on_point/off_point rising", ons),
                                    time_error(run, "relay", "u - on_point/off_point falling", offs));
    const double e_x = value_error(run, x_exact);
    print_measured(std::string("relay oscillator, ") + solver, e_times, e_x);
    EXPECT_LT(e_times, 1e-8) << solver;
    EXPECT_LT(e_x, 1e-8) << solver;
  }
}

TEST(RelayModes, WithoutZeroCrossingItIsDiscreteAsBefore) {
  // zero_crossing false: the relay is discrete again, switching at the grid times; the values
  // are those blockrun gave before the blocks had modes (commit 449ad6b).
  const ModesRun run = run_modes(kRelayOscillator, kRelayOscillatorLinks, simulation("ode45", 0, 5, false));
  EXPECT_TRUE(run.events.empty());
  ASSERT_EQ(run.log.rows(), 51);
  const int rows[] = {6, 10, 27, 50};
  const double before[] = {0.59999999999999987, -0.20000000000000015, -0.30000000000000004, 0.49999999999999911};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(run.log(rows[i], 1), before[i]) << "row " << rows[i];
}
