// The continuous forms of PID and TransportDelay (docs/diagram-format.md#48-simulinks-common-blocks): without a sample_time under a
// continuous solver they are continuous-rate, evaluated at the solver's times, against
// closed-form and hand-worked values.
#include <cmath>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// e -> PID -> log, e a Constant 3: with P = 0, I = 2, u = I x with x' = e: the ramp u = 6 t.
TEST(PIDContinuous, IntegralOnlyOnAConstantErrorIsARamp) {
  for (const char* solver : {"ode1", "ode4", "ode45"}) {
    SCOPED_TRACE(solver);
    Simulator sim(compile_text(diagram(
        R"({"name": "e", "type": "Constant", "params": {"value": 3}},
           {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}},
           {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "e", "to": "pid"}, {"from": "pid", "to": "log"})",
        R"({"dt": 0.1, "t_final": 1, "solver": ")" + std::string(solver) + "\"}")));
    const ProgramBlock* pid = sim.program().find("pid");
    ASSERT_NE(pid, nullptr);
    EXPECT_TRUE(pid->continuous_rate);
    EXPECT_EQ(pid->state_size, 2);  // x and z
    ASSERT_TRUE(sim.run().completed);
    const Eigen::MatrixXd m = sim.log("log");
    for (int k = 0; k <= 10; ++k) EXPECT_NEAR(m(k, 1), 6 * m(k, 0), 1e-12) << "t = " << m(k, 0);
  }
}

TEST(PIDContinuous, AutoPicksOde45ForAPIDOrTransportDelayWithoutSampleTime) {
  // No other continuous block: `auto` still takes the continuous form, as Simulink does.
  const Program alone = compile_text(diagram(R"({"name": "e", "type": "Constant", "params": {"value": 3}},
                                                {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}})",
                                             R"({"from": "e", "to": "pid"})"));
  EXPECT_EQ(alone.solver().name, "ode45");
  EXPECT_EQ(alone.solver_choice(), "auto: 'pid' (PID) has no sample_time, so it takes its continuous form");
  EXPECT_TRUE(alone.find("pid")->continuous_rate);
  EXPECT_EQ(alone.find("pid")->state_size, 2);
  const Program delay = compile_text(diagram(R"({"name": "c", "type": "Clock"},
                                                {"name": "td", "type": "TransportDelay", "params": {"delay": 0.25}})",
                                             R"({"from": "c", "to": "td"})"));
  EXPECT_EQ(delay.solver().name, "ode45");
  EXPECT_TRUE(delay.find("td")->continuous_rate);
  // With a sample_time, `auto` stays discrete.
  const Program sampled_alone = compile_text(diagram(R"({"name": "e", "type": "Constant", "params": {"value": 3}},
                                                        {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}, "sample_time": 0.2})",
                                                     R"({"from": "e", "to": "pid"})"));
  EXPECT_EQ(sampled_alone.solver().name, "discrete");
  EXPECT_EQ(sampled_alone.solver_choice(), "auto: no block has continuous state");
}

// r = 1 -> e = r - y -> PID (P = 1, I = 1, D = 0.1, N = 20) -> a DiscreteIntegrator y: no
// continuous block but the PID. Under `auto` the run is the one under ode45 (the continuous PID,
// whose filter z' = N (e - z) is integrated), not the discrete PID's forward Euler.
TEST(PIDContinuous, AutoGivesTheContinuousPIDsResponseBesideADiscretePlant) {
  const auto y_at_end = [](const char* solver) {
    Simulator sim(compile_text(diagram(
        R"({"name": "r", "type": "Constant", "params": {"value": 1}}, {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
           {"name": "pid", "type": "PID", "params": {"P": 1, "I": 1, "D": 0.1, "N": 20}},
           {"name": "plant", "type": "DiscreteIntegrator"},
           {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "r", "to": "e.in1"}, {"from": "plant", "to": ["e.in2", "log"]}, {"from": "e", "to": "pid"},
           {"from": "pid", "to": "plant"})",
        std::string(R"({"dt": 0.01, "t_final": 5)") + (solver ? std::string(R"(, "solver": ")") + solver + "\"" : "") + "}")));
    EXPECT_TRUE(sim.run().completed);
    const Eigen::MatrixXd m = sim.log("log");
    return m(m.rows() - 1, 1);
  };
  EXPECT_EQ(y_at_end(nullptr), y_at_end("ode45"));
  EXPECT_NE(y_at_end(nullptr), y_at_end("discrete"));
}

TEST(PIDContinuous, DiscreteWithASampleTimeOrUnderTheDiscreteSolver) {
  // The solver `discrete` named: the discrete form.
  const Program alone = compile_text(diagram(R"({"name": "e", "type": "Constant", "params": {"value": 3}},
                                                {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}})",
                                             R"({"from": "e", "to": "pid"})", R"({"dt": 0.1, "t_final": 1, "solver": "discrete"})"));
  EXPECT_EQ(alone.solver().name, "discrete");
  EXPECT_FALSE(alone.find("pid")->continuous_rate);
  EXPECT_EQ(alone.find("pid")->state_size, 0);
  // A sample_time beside a continuous plant.
  const Program sampled = compile_text(diagram(R"({"name": "e", "type": "Constant", "params": {"value": 3}},
                                                  {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}, "sample_time": 0.2},
                                                  {"name": "x", "type": "Integrator"})",
                                               R"({"from": "e", "to": "pid"}, {"from": "pid", "to": "x"})"));
  EXPECT_EQ(sampled.solver().name, "ode45");
  EXPECT_FALSE(sampled.find("pid")->continuous_rate);
  EXPECT_EQ(sampled.find("pid")->state_size, 0);
}

// r = 1 -> e = r - y -> PID (P = 1, I = 1) -> plant 1/(s + 1) -> y. C(s) = (s + 1)/s cancels
// the plant's pole: the loop is 1/s, so y = 1 - exp(-t) and u = e + x = exp(-t) + (1 - exp(-t)) = 1.
std::string pi_loop(bool sampled) {
  return diagram(
      std::string(R"({"name": "r", "type": "Constant", "params": {"value": 1}},
         {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "pid", "type": "PID", "params": {"P": 1, "I": 1})") +
          (sampled ? R"(, "sample_time": 0.01)" : "") + R"(},
         {"name": "plant", "type": "TransferFunction", "params": {"numerator": [1], "denominator": [1, 1]}},
         {"name": "ylog", "type": "ToWorkspace"}, {"name": "ulog", "type": "ToWorkspace"})",
      R"({"from": "r", "to": "e.in1"}, {"from": "plant", "to": ["e.in2", "ylog"]}, {"from": "e", "to": "pid"},
         {"from": "pid", "to": ["plant", "ulog"]})",
      R"({"dt": 0.01, "t_final": 2, "solver": "ode4"})");
}

double pi_loop_worst_error(Simulator& sim) {
  EXPECT_TRUE(sim.run().completed);
  const Eigen::MatrixXd y = sim.log("ylog");
  double worst = 0;
  for (Eigen::Index k = 0; k < y.rows(); ++k) worst = std::max(worst, std::abs(y(k, 1) - (1 - std::exp(-y(k, 0)))));
  return worst;
}

TEST(PIDContinuous, ProportionalIntegralOnAFirstOrderPlantIsTheClosedForm) {
  Simulator sim(compile_text(pi_loop(false)));
  EXPECT_LT(pi_loop_worst_error(sim), 1e-9);  // RK4 at h = 0.01
  const Eigen::MatrixXd u = sim.log("ulog");
  for (Eigen::Index k = 0; k < u.rows(); ++k) EXPECT_NEAR(u(k, 1), 1.0, 1e-9) << "t = " << u(k, 0);
  // The same PID with a sample_time runs its discrete form, a zero-order hold: off by O(dt).
  Simulator sampled(compile_text(pi_loop(true)));
  EXPECT_GT(pi_loop_worst_error(sampled), 1e-4);
}

// Clamping in the continuous form: P = 0, I = 1, upper 0.42, e = 1 then -1 from t = 1 (a Step on
// the grid), ode4 at h = 0.1. From x = 0.4 the step's stages see x = 0.4, 0.45, 0.4, 0.5: the
// two above 0.42 have x' = 0, so x = 0.4 + 0.1/6 (1 + 0 + 2 + 0) = 0.45, where it holds (every
// stage clamped) until e turns; then x = 0.45 - (t - 1) and u = min(x, 0.42): u(1.2) = 0.25.
// Without the clamp x would be 1 at t = 1 and u would stay at 0.42 until t = 1.58.
TEST(PIDContinuous, ClampingHoldsTheIntegratorWhileItWindsUp) {
  Simulator sim(compile_text(diagram(
      R"({"name": "e", "type": "Step", "params": {"time": 1, "before": 1, "after": -1}},
         {"name": "pid", "type": "PID", "params": {"P": 0, "I": 1, "upper": 0.42}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "e", "to": "pid"}, {"from": "pid", "to": "log"})", R"({"dt": 0.1, "t_final": 1.5, "solver": "ode4"})")));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(m(k, 1), 0.1 * k, 1e-12);
  for (int k = 5; k <= 10; ++k) EXPECT_NEAR(m(k, 1), 0.42, 1e-12) << "t = " << m(k, 0);  // x = 0.45, clipped
  EXPECT_NEAR(m(11, 1), 0.35, 1e-12);
  EXPECT_NEAR(m(12, 1), 0.25, 1e-12);
  EXPECT_NEAR(m(15, 1), -0.05, 1e-12);
}

// u -> TransportDelay (0.25 s, dt = 0.1: d = 2.5 steps) -> y -> Integrator -> x, under ode4.
std::string delayed_into_integrator(const std::string& source) {
  return diagram(R"({"name": "u", )" + source + R"(},
       {"name": "delay", "type": "TransportDelay", "params": {"delay": 0.25}},
       {"name": "x", "type": "Integrator"},
       {"name": "ylog", "type": "ToWorkspace"}, {"name": "xlog", "type": "ToWorkspace"})",
                 R"({"from": "u", "to": "delay"}, {"from": "delay", "to": ["x", "ylog"]}, {"from": "x", "to": "xlog"})",
                 R"({"dt": 0.1, "t_final": 2, "solver": "ode4"})");
}

// A ramp u = t: its records interpolate exactly, so y(tau) = max(0, tau - 0.25) at every time the
// solver asks. RK4 on an x-independent integrand is Simpson's rule, exact on each interval where
// y is linear; on [0.2, 0.3] the kink at 0.25 is its midpoint: Simpson gives 0.1/6 (0 + 4*0 +
// 0.05) = 0.05/60 instead of 0.05^2/2 = 0.00125, so x(t) = (t - 0.25)^2/2 - 1/2400 for t >= 0.3.
TEST(TransportDelayContinuous, ARampDelayedAndIntegratedIsHandWorked) {
  Simulator sim(compile_text(delayed_into_integrator(R"("type": "Clock")")));
  EXPECT_TRUE(sim.program().find("delay")->continuous_rate);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd y = sim.log("ylog"), x = sim.log("xlog");
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    EXPECT_NEAR(y(k, 1), std::max(0.0, t - 0.25), 1e-12) << "t = " << t;
    const double expected = k <= 2 ? 0.0 : (t - 0.25) * (t - 0.25) / 2 - 1.0 / 2400;
    EXPECT_NEAR(x(k, 1), expected, 1e-12) << "t = " << t;
  }
}

// A sine u = sin t: y(t_k) = (sin(t_k - 0.2) + sin(t_k - 0.3))/2 (half way between two records);
// x against the closed form 1 - cos(t - 0.25): the linear interpolation is off by at most
// dt^2/8 max|u''| = 1.25e-3 over 1.75 s, plus Simpson's error at the kinks (the interval midpoints),
// h |2 f_m - f_a - f_b|/12 <= 0.1 * (0.05^2)/12 per interval, 20 intervals: 2.6e-3 in all. A
// zero-order hold inside the integration (the discrete form) would be off by about 0.05.
TEST(TransportDelayContinuous, ASineDelayedAndIntegratedIsWithinTheInterpolationError) {
  Simulator sim(compile_text(delayed_into_integrator(R"("type": "Sine")")));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd y = sim.log("ylog"), x = sim.log("xlog");
  for (int k = 3; k <= 20; ++k) {
    const double t = 0.1 * k;
    EXPECT_NEAR(y(k, 1), (std::sin(t - 0.2) + std::sin(t - 0.3)) / 2, 1e-12) << "t = " << t;
    EXPECT_NEAR(x(k, 1), 1 - std::cos(t - 0.25), 2.6e-3) << "t = " << t;
  }
  EXPECT_GT(std::abs(x(20, 1) - (1 - std::cos(1.75))), 1e-5);  // the error is there, and small
}

}  // namespace
}  // namespace blockrun::testing
