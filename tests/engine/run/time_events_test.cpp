// Time events of the sources (docs/diagram-format.md#events): PulseGenerator's edges, the square
// SignalGenerator's sign changes and a zero-order-hold FromWorkspace's sample times, between grid
// times, integrated twice under ode45 and cvode against the closed forms, with their rows in the
// event log; and zero_crossing false, which steps over them.
#include <cmath>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A source integrated twice, logged: x1 = int source, x2 = int x1.
std::string integrated_twice(const std::string& source, const std::string& solver, bool zero_crossing = true,
                             double t_final = 1) {
  return diagram(R"({"name": "src", )" + source + R"(},
                    {"name": "i1", "type": "Integrator"}, {"name": "i2", "type": "Integrator"},
                    {"name": "log", "type": "ToWorkspace"}, {"name": "mux", "type": "Mux", "params": {"inputs": 2}})",
                 R"({"from": "src", "to": "i1"}, {"from": "i1", "to": ["i2", "mux.in1"]}, {"from": "i2", "to": "mux.in2"},
                    {"from": "mux", "to": "log"})",
                 R"({"dt": 0.1, "t_final": )" + number_text(t_final) + R"(, "solver": ")" + solver +
                     R"(", "rtol": 1e-10, "atol": 1e-12)" + (zero_crossing ? "" : R"(, "zero_crossing": false)") + "}");
}

// The first and second integrals of a signal that is `height` on [a, b] and 0 elsewhere.
double first_integral(double t, double a, double b, double height) { return height * std::clamp(t - a, 0.0, b - a); }
double second_integral(double t, double a, double b, double height) {
  if (t <= a) return 0;
  if (t <= b) return height * (t - a) * (t - a) / 2;
  return height * ((b - a) * (b - a) / 2 + (b - a) * (t - b));
}

// The pulse: amplitude 1, period 0.3, 40 % (0.12 s) on, first rising edge at 0.05: on over
// [0.05, 0.17], [0.35, 0.47], [0.65, 0.77], [0.95, 1.07], no edge on the 0.1 s grid.
const char* const kPulse = R"("type": "PulseGenerator", "params": {"period": 0.3, "pulse_width": 40, "phase_delay": 0.05})";
double pulse_x1(double t) {
  double x = 0;
  for (double a : {0.05, 0.35, 0.65, 0.95}) x += first_integral(t, a, a + 0.12, 1);
  return x;
}
double pulse_x2(double t) {
  double x = 0;
  for (double a : {0.05, 0.35, 0.65, 0.95}) x += second_integral(t, a, a + 0.12, 1);
  return x;
}

// The largest error of the two integrals over the grid times.
template <class F1, class F2>
double worst_error(const Eigen::MatrixXd& log, F1 x1, F2 x2) {
  double worst = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r) {
    const double t = log(r, 0);
    worst = std::max({worst, std::abs(log(r, 1) - x1(t)), std::abs(log(r, 2) - x2(t))});
  }
  return worst;
}

TEST(TimeEvents, PulseGeneratorEdgesAreLocatedUnderOde45AndCvode) {
  for (const char* solver : {"ode45", "cvode"}) {
    SCOPED_TRACE(solver);
    Simulator sim(compile_text(integrated_twice(kPulse, solver)));
    const RunResult result = sim.run();
    ASSERT_TRUE(result.completed);
    const Eigen::MatrixXd log = sim.log("log");
    ASSERT_EQ(log.rows(), 11);
    EXPECT_LE(worst_error(log, pulse_x1, pulse_x2), 1e-9);
    EXPECT_NEAR(log(10, 1), 0.41, 1e-9);  // three whole pulses and 0.05 s of the fourth
    // Each edge once, in time order: rising at 0.05 + 0.3 n, falling 0.12 s later.
    const std::vector<double> edges = {0.05, 0.17, 0.35, 0.47, 0.65, 0.77, 0.95};
    ASSERT_EQ(result.events.size(), edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) {
      EXPECT_NEAR(result.events[i].t, edges[i], 1e-15);
      EXPECT_EQ(result.events[i].block, "src");
      EXPECT_EQ(result.events[i].event, "time");
      EXPECT_EQ(result.events[i].detail, i % 2 == 0 ? "rising edge" : "falling edge");
    }
  }
}

TEST(TimeEvents, WithoutZeroCrossingThePulseIsNotLocatedAndNothingIsLogged) {
  Simulator sim(compile_text(integrated_twice(kPulse, "ode45", false)));
  const RunResult result = sim.run();
  ASSERT_TRUE(result.completed);
  EXPECT_TRUE(result.events.empty());
  // The solver steps over the edges as it did before time events (section 3.1): not exact.
  EXPECT_GT(worst_error(sim.log("log"), pulse_x1, pulse_x2), 1e-9);
}

TEST(TimeEvents, TheEventLogFileHasOneTimeRowPerEdge) {
  TempDir dir;
  Simulator sim(compile_text(integrated_twice(kPulse, "ode45", true, 0.4)));
  RunOptions options;
  options.out_dir = dir.path();
  ASSERT_TRUE(sim.run(options).completed);
  EXPECT_EQ(read_lines(dir.path() / "events.csv"),
            (std::vector<std::string>{"t,block,event,detail", "0.050000000000000003,src,time,rising edge",
                                      "0.16999999999999998,src,time,falling edge", "0.34999999999999998,src,time,rising edge"}));
}

// The square wave 2 sign(sin(2 pi 1.3 t)): sign changes at multiples of 1/2.6 s, none on the grid.
// Its integral is the triangle 2 min(tau, T - tau), tau = t mod T, T = 1/1.3.
TEST(TimeEvents, SquareWaveSignChangesAreLocated) {
  const double T = 1 / 1.3;
  const auto x1 = [T](double t) {
    const double tau = std::fmod(t, T);
    return 2 * std::min(tau, T - tau);
  };
  // Its integral: the area under the triangles, T^2/2 per period (a quarter of 2 T^2 each half).
  const auto x2 = [T](double t) {
    const double periods = std::floor(t / T), tau = t - periods * T;
    const double whole = periods * T * T / 2;
    if (tau <= T / 2) return whole + tau * tau;
    const double rest = T - tau;
    return whole + T * T / 2 - rest * rest;
  };
  for (const char* solver : {"ode45", "cvode"}) {
    SCOPED_TRACE(solver);
    Simulator sim(compile_text(integrated_twice(R"("type": "SignalGenerator", "params": {"waveform": "square", "amplitude": 2, "frequency": 1.3})",
                                                solver, true, 2)));
    const RunResult result = sim.run();
    ASSERT_TRUE(result.completed);
    EXPECT_LE(worst_error(sim.log("log"), x1, x2), 1e-9);
    ASSERT_EQ(result.events.size(), 5u);  // at 1/2.6, 2/2.6, ... 5/2.6 = 1.92
    for (int m = 1; m <= 5; ++m) {
      EXPECT_NEAR(result.events[m - 1].t, m / 2.6, 1e-15);
      EXPECT_EQ(result.events[m - 1].detail, m % 2 == 1 ? "falling edge" : "rising edge");
    }
  }
}

// Samples 1, 3, -2 at 0, 0.25, 0.55 held: x1 = 0.25 + 3 (t - 0.25) up to 0.55, then 1.15 - 2 (t - 0.55).
TEST(TimeEvents, ZeroOrderHoldFromWorkspaceSamplesAreLocated) {
  const auto x1 = [](double t) {
    return first_integral(t, 0, 0.25, 1) + first_integral(t, 0.25, 0.55, 3) + first_integral(t, 0.55, 10, -2);
  };
  const auto x2 = [](double t) {
    return second_integral(t, 0, 0.25, 1) + second_integral(t, 0.25, 0.55, 3) + second_integral(t, 0.55, 10, -2);
  };
  for (const char* solver : {"ode45", "cvode"}) {
    SCOPED_TRACE(solver);
    Simulator sim(compile_text(integrated_twice(
        R"("type": "FromWorkspace", "params": {"time": [0, 0.25, 0.55], "data": [[1], [3], [-2]], "interpolation": "zoh"})",
        solver)));
    const RunResult result = sim.run();
    ASSERT_TRUE(result.completed);
    EXPECT_LE(worst_error(sim.log("log"), x1, x2), 1e-9);
    ASSERT_EQ(result.events.size(), 2u);
    EXPECT_EQ(result.events[0].t, 0.25);
    EXPECT_EQ(result.events[1].t, 0.55);
    EXPECT_EQ(result.events[1].detail, "sample");
  }
}

// next_time_event by whole counts: strictly after t, and an edge the solver stopped at is not
// returned again.
TEST(TimeEvents, NextEdgeIsStrictlyLaterAndNeverTheSameOneAgain) {
  Program p = compile_text(integrated_twice(kPulse, "ode45"));
  const Block& pulse = *p.blocks()[index_of(p, "src")].block;
  double t = 0;
  std::vector<double> seen;
  for (int i = 0; i < 8; ++i) {
    const double next = pulse.next_time_event(t);
    ASSERT_GT(next, t);
    seen.push_back(next);
    t = next;
  }
  const std::vector<double> expected = {0.05, 0.17, 0.35, 0.47, 0.65, 0.77, 0.95, 1.07};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(seen[i], expected[i], 1e-15);
}

}  // namespace
}  // namespace blockrun::testing
