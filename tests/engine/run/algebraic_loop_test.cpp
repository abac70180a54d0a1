// Algebraic loops solved at run time (docs/diagram-format.md#algebraic-loops), against numbers
// worked by hand and by SciPy: Newton's method on loop(v) - v = 0 at every evaluation, to
// |residual| <= 1e-12 * max(1, |v|); not converging in 50 iterations stops the run.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

const char* const kSolve = R"(, "algebraic_loops": "solve"})";

TEST(AlgebraicLoop, ThreeTimesUMinusYIsThreeQuartersOfU) {
  // y = 3 (u - y) with u = t: y = 3t/4 at every step.
  Simulator sim(compile_text(diagram(R"({"name": "u", "type": "Clock"},
                                        {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
                                        {"name": "y", "type": "Gain", "params": {"gain": 3}},
                                        {"name": "log", "type": "ToWorkspace"})",
                                     R"({"from": "u", "to": "e.in1"}, {"from": "e", "to": "y"}, {"from": "y", "to": ["e.in2", "log"]})",
                                     std::string(R"({"dt": 0.1, "t_final": 2)") + kSolve)));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 21);
  for (int k = 0; k < m.rows(); ++k) EXPECT_NEAR(m(k, 1), 0.75 * m(k, 0), 1e-10) << "k = " << k;
}

TEST(AlgebraicLoop, VEqualsCosVIsTheDottieNumber) {
  Simulator sim(compile_text(diagram(R"J({"name": "f", "type": "Fcn", "params": {"expression": "cos(u1)"}},
                                        {"name": "log", "type": "ToWorkspace"})J",
                                     R"({"from": "f", "to": ["f", "log"]})", std::string(R"({"dt": 0.1, "t_final": 0.3)") + kSolve)));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  const Eigen::MatrixXd m = sim.log("log");
  for (int k = 0; k < m.rows(); ++k) EXPECT_NEAR(m(k, 1), 0.7390851332151607, 1e-10) << "k = " << k;
}

TEST(AlgebraicLoop, InsideAnOdeAgainstScipy) {
  // x' = -v, v = x - 0.5 v^3, x(0) = 1, under ode45: the loop is solved at every evaluation of
  // the derivatives. SciPy (benchmarks/scipy_algebraic_loop.py: v in closed form, DOP853 at
  // rtol 1e-13) gives at t = 1, 2, 3:
  const double expected_x[] = {0.42479333860192714, 0.1618787516399959, 0.059884669131161049};
  const double expected_v[] = {0.39417182014398555, 0.15983700430078729, 0.059777864228818922};
  Simulator sim(compile_text(diagram(R"({"name": "x", "type": "Integrator", "params": {"initial": 1}},
                                        {"name": "mux", "type": "Mux", "params": {"inputs": 2}},
                                        {"name": "v", "type": "Fcn", "params": {"expression": "u1 - 0.5*u2^3"}},
                                        {"name": "neg", "type": "Gain", "params": {"gain": -1}},
                                        {"name": "log_x", "type": "ToWorkspace"},
                                        {"name": "log_v", "type": "ToWorkspace"})",
                                     R"({"from": "x", "to": ["mux.in1", "log_x"]}, {"from": "mux", "to": "v"},
                                        {"from": "v", "to": ["mux.in2", "neg", "log_v"]}, {"from": "neg", "to": "x"})",
                                     std::string(R"({"dt": 0.1, "t_final": 3, "solver": "ode45", "rtol": 1e-11, "atol": 1e-13)") +
                                         kSolve)));
  ASSERT_EQ(sim.program().notes(), (std::vector<std::string>{"algebraic loop mux -> v -> mux solved at mux.in2 (Newton)"}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  const Eigen::MatrixXd x = sim.log("log_x"), v = sim.log("log_v");
  ASSERT_EQ(x.rows(), 31);
  for (int i = 0; i < 3; ++i) {
    const int k = 10 * (i + 1);
    EXPECT_NEAR(x(k, 1), expected_x[i], 1e-7) << "t = " << x(k, 0);
    EXPECT_NEAR(v(k, 1), expected_v[i], 1e-7) << "t = " << v(k, 0);
    // The loop itself holds at the grid times to Newton's tolerance.
    EXPECT_NEAR(v(k, 1), x(k, 1) - 0.5 * std::pow(v(k, 1), 3), 1e-12);
  }
}

TEST(AlgebraicLoop, ALoopWithoutASolutionStopsTheRunNamingItsBlocksAndTheTime) {
  // v = v + (t > 0.25)(1 + 0.5 sin v): any v until t = 0.25, none from t = 0.375 on.
  Simulator sim(compile_text(diagram(
      R"J({"name": "f", "type": "Fcn", "params": {"expression": "u1 + (t > 0.25)*(1 + 0.5*sin(u1))"}},
         {"name": "log", "type": "ToWorkspace"})J",
      R"({"from": "f", "to": ["f", "log"]})", std::string(R"({"dt": 0.125, "t_final": 1)") + kSolve)));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->kind(), Error::Kind::RunFailed);
  EXPECT_EQ(r.failure->message(),
            "algebraic loop f -> f solved at f.in failed at step 3 (t = 0.375): it did not converge in 50 Newton iterations "
            "(|residual| = " + r.failure->message().substr(r.failure->message().rfind('=') + 2));
  EXPECT_EQ(r.failure->where().block, "f");
  EXPECT_EQ(r.steps_run, 3);  // the steps before logged
}

}  // namespace
}  // namespace blockrun::testing
