// Continuous time (docs/diagram-format.md#31-continuous-time): the solvers' formulas and orders, the variable-step solvers
// against closed forms, a stiff system, a continuous plant under a digital controller against
// its exact zero-order-hold solution, and the refusals and run failures.
#include <cstring>

#include <unsupported/Eigen/MatrixFunctions>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// x'' = -x as x' = A x (A = [0 1; -1 0]), x(0) = (1, 0): x1 = cos t. The input is an unused 0.
std::string oscillator(const std::string& solver, double dt, const std::string& extra = "") {
  return diagram(R"({"name": "zero", "type": "Constant", "params": {"value": 0}},
                    {"name": "osc", "type": "StateSpace", "params": {"A": [[0, 1], [-1, 0]], "B": [[0], [0]],
                     "C": [[1, 0]], "initial": [1, 0]}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "zero", "to": "osc"}, {"from": "osc", "to": "log"})",
                 R"({"dt": )" + number_text(dt) + R"(, "t_final": 1, "solver": ")" + solver + "\"" + extra + "}");
}

Eigen::MatrixXd run_log(const std::string& text, const std::string& log = "log") {
  Simulator sim(compile_text(text));
  const RunResult r = sim.run();
  EXPECT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  return sim.log(log);
}

double final_error(const std::string& solver, double dt) {
  const Eigen::MatrixXd log = run_log(oscillator(solver, dt));
  return std::abs(log(log.rows() - 1, 1) - std::cos(1.0));
}

TEST(Continuous, FixedStepSolversHaveTheirOrders) {
  const struct {
    const char* solver;
    double ratio;
  } cases[] = {{"ode1", 2}, {"ode2", 4}, {"ode4", 16}};
  for (const auto& c : cases) {
    const double e1 = final_error(c.solver, 0.02), e2 = final_error(c.solver, 0.01);
    EXPECT_NEAR(e1 / e2, c.ratio, 0.15 * c.ratio) << c.solver << ": " << e1 << " then " << e2;
  }
}

TEST(Continuous, Ode4IsTheRungeKuttaRecursion) {
  const double h = 0.05;
  const Eigen::MatrixXd log = run_log(oscillator("ode4", h));
  Eigen::Matrix2d A;
  A << 0, 1, -1, 0;
  Eigen::Vector2d x(1, 0);
  for (Eigen::Index k = 0; k < log.rows(); ++k) {
    EXPECT_NEAR(log(k, 1), x(0), 1e-15) << "step " << k;
    const Eigen::Vector2d k1 = A * x, k2 = A * (x + h / 2 * k1), k3 = A * (x + h / 2 * k2), k4 = A * (x + h * k3);
    x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

// y = -u, counting its output() calls; `repeatable` says so (Block::declare_output_repeatable).
template <bool repeatable>
class CountingNegate final : public Block {
 public:
  static BlockInfo info() {
    return BlockInfo(repeatable ? "CountingNegateRepeatable" : "CountingNegate", "test", "y = -u, counting its outputs.")
        .input("in", "u")
        .output("out", "-u");
  }
  explicit CountingNegate(const Params& p) : Block(p) {
    add_input("in");
    add_output("out");
    if (repeatable) declare_output_repeatable();
  }
  void infer_sizes(SizeContext& s) override { s.set_output(0, s.input(0)); }
  void initialize() override { calls = 0; }
  void output(const Step&) override {
    ++calls;
    out(0) = -in(0);
  }
  long calls = 0;
};

// x' = -x through the counting block, 10 steps of ode4.
std::string decay(const std::string& type) {
  return diagram(R"({"name": "x", "type": "Integrator", "params": {"initial": 1}},
                    {"name": "neg", "type": ")" + type + R"("}, {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "x", "to": ["neg", "log"]}, {"from": "neg", "to": "x"})",
                 R"({"dt": 0.1, "t_final": 1, "solver": "ode4"})");
}

// RK4's k1 = f(t_k, x_k) is taken from phase 1's outputs when every recomputed block's output is
// repeatable: 11 phase-1 calls and 3 of the 4 stages per step, the same numbers bit for bit.
TEST(Continuous, Ode4TakesK1FromPhaseOneWhenTheOutputsAreRepeatable) {
  static const bool added = [] {
    test_registry().add<CountingNegate<true>>();
    test_registry().add<CountingNegate<false>>();
    return true;
  }();
  (void)added;
  Simulator reused(compile_text(decay("CountingNegateRepeatable")));
  Simulator recomputed(compile_text(decay("CountingNegate")));
  ASSERT_TRUE(reused.run().completed);
  ASSERT_TRUE(recomputed.run().completed);
  const auto calls = [](const Simulator& sim) {
    for (const auto& b : sim.program().blocks())
      if (b.path == "neg") return b.type == "CountingNegate" ? static_cast<CountingNegate<false>&>(*b.block).calls
                                                            : static_cast<CountingNegate<true>&>(*b.block).calls;
    return -1L;
  };
  EXPECT_EQ(calls(reused), 11 + 3 * 10);
  EXPECT_EQ(calls(recomputed), 11 + 4 * 10);
  const Eigen::MatrixXd a = reused.log("log"), b = recomputed.log("log");
  ASSERT_EQ(a.rows(), 11);
  ASSERT_EQ(b.rows(), 11);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0);
  EXPECT_NEAR(a(10, 1), std::exp(-1.0), 1e-6);
}

// A second-order step response, wn^2 / (s^2 + 2 zeta wn s + wn^2), zeta = 0.3, wn = 5.
std::string second_order(const std::string& solver, const std::string& rtol) {
  return diagram(R"({"name": "u", "type": "Step", "params": {"time": 0}},
                    {"name": "tf", "type": "TransferFunction", "params": {"numerator": [25], "denominator": [1, 3, 25]}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "u", "to": "tf"}, {"from": "tf", "to": "log"})",
                 R"({"dt": 0.1, "t_final": 3, "solver": ")" + solver + R"(", "rtol": )" + rtol +
                     R"(, "atol": 1e-12, "max_step": 1})");
}

double second_order_error(const std::string& solver, const std::string& rtol) {
  const Eigen::MatrixXd log = run_log(second_order(solver, rtol));
  const double zeta = 0.3, wn = 5, wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  double worst = 0;
  for (Eigen::Index k = 0; k < log.rows(); ++k) {
    const double t = log(k, 0);
    const double y = 1 - std::exp(-zeta * wn * t) / std::sqrt(1 - zeta * zeta) * std::sin(wd * t + phi);
    worst = std::max(worst, std::abs(log(k, 1) - y));
  }
  return worst;
}

TEST(Continuous, VariableStepSolversMeetTightTolerances) {
  EXPECT_LT(second_order_error("ode45", "1e-10"), 1e-8);
  EXPECT_LT(second_order_error("cvode", "1e-10"), 1e-7);
  // and the error follows the tolerance
  EXPECT_GT(second_order_error("ode45", "1e-5"), 10 * second_order_error("ode45", "1e-10"));
}

// x' = diag(-1e5, -1) x + (1e5, 1) u, u = 1, x(0) = 0: x1 reaches 1 within 1e-4 s, x2 = 1 - e^-t.
std::string stiff(const std::string& solver) {
  return diagram(R"({"name": "u", "type": "Constant", "params": {"value": 1}},
                    {"name": "sys", "type": "StateSpace", "params": {"A": [[-1e5, 0], [0, -1]], "B": [[1e5], [1]],
                     "C": [[1, 0], [0, 1]]}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "u", "to": "sys"}, {"from": "sys", "to": "log"})",
                 R"({"dt": 0.1, "t_final": 1, "solver": ")" + solver + R"(", "max_step": 1})");
}

TEST(Continuous, CvodeSolvesAStiffSystemWithFarFewerEvaluations) {
  long evaluations[2];
  int i = 0;
  for (const std::string solver : {"cvode", "ode45"}) {
    Simulator sim(compile_text(stiff(solver)));
    const RunResult r = sim.run();
    ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
    const Eigen::MatrixXd log = sim.log("log");
    for (Eigen::Index k = 1; k < log.rows(); ++k) {
      EXPECT_NEAR(log(k, 1), 1.0, 1e-5) << solver << " t = " << log(k, 0);
      EXPECT_NEAR(log(k, 2), 1.0 - std::exp(-log(k, 0)), 1e-5) << solver << " t = " << log(k, 0);
    }
    evaluations[i++] = r.derivative_evaluations;
  }
  EXPECT_LT(10 * evaluations[0], evaluations[1]) << "cvode " << evaluations[0] << ", ode45 " << evaluations[1];
}

// x' = -x + u under a digital controller u_k = 2 - 3 x_k every 0.1 s: at the controller's hits,
// x_{k+1} = e^{-T} x_k + (1 - e^{-T}) u_k exactly.
TEST(Continuous, DigitalControllerOnAContinuousPlantIsTheExactZeroOrderHold) {
  const std::string text = diagram(
      R"({"name": "r", "type": "Constant", "params": {"value": 2}},
         {"name": "u", "type": "Sum", "params": {"signs": "+-"}, "sample_time": 0.1},
         {"name": "k", "type": "Gain", "params": {"gain": 3}, "sample_time": 0.1},
         {"name": "plant", "type": "StateSpace", "params": {"A": -1, "B": 1, "C": 1, "initial": 0.5}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "r", "to": "u.in1"}, {"from": "k", "to": "u.in2"}, {"from": "u", "to": "plant"},
         {"from": "plant", "to": ["k", "log"]})",
      R"({"dt": 0.1, "t_final": 2, "solver": "ode45", "rtol": 1e-12, "atol": 1e-14})");
  const Eigen::MatrixXd log = run_log(text);
  const double a = std::exp(-0.1);
  double x = 0.5;
  for (Eigen::Index k = 0; k < log.rows(); ++k) {
    EXPECT_NEAR(log(k, 1), x, 1e-11) << "t = " << log(k, 0);
    x = a * x + (1 - a) * (2 - 3 * x);
  }
}

TEST(Continuous, IntegratorHoldsAtItsLimit) {
  const Eigen::MatrixXd log = run_log(diagram(
      R"({"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "x", "type": "Integrator", "params": {"upper": 0.25}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "one", "to": "x"}, {"from": "x", "to": "log"})", R"({"dt": 0.1, "t_final": 1, "solver": "ode4"})"));
  for (Eigen::Index k = 0; k < log.rows(); ++k) EXPECT_NEAR(log(k, 1), std::min(0.1 * k, 0.25), 1e-15) << k;
}

TEST(Continuous, RefusalsSayWhatAndWhere) {
  const std::string integrator = R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                                    {"name": "x", "type": "Integrator"})";
  const std::string link = R"({"from": "one", "to": "x"})";
  Error e = expect_error([&] { compile_text(diagram(integrator, link, R"({"dt": 0.1, "t_final": 1, "solver": "discrete"})")); });
  EXPECT_NE(e.message().find("'x' (Integrator) has continuous state"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("ode45"), std::string::npos) << e.what();
  e = expect_error([&] { compile_text(diagram(integrator, link, R"({"dt": 0.1, "t_final": 1, "solver": "ode455"})")); });
  EXPECT_NE(e.hint().find("ode45"), std::string::npos) << e.what();
  e = expect_error([&] { compile_text(diagram(integrator, link, R"({"dt": 0.1, "t_final": 1, "solver": "ode4", "rtol": 1e-3})")); });
  EXPECT_NE(e.message().find("rtol"), std::string::npos) << e.what();
  e = expect_error([&] {
    compile_text(diagram(R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                            {"name": "x", "type": "Integrator", "params": {"initial": 2, "upper": 1}})",
                         link));
  });
  EXPECT_EQ(e.where().parameter, "initial") << e.what();
  e = expect_error([&] {
    compile_text(diagram(R"({"name": "tf", "type": "TransferFunction", "params": {"numerator": [1, 0, 0], "denominator": [1, 1]}})", ""));
  });
  EXPECT_NE(e.message().find("not proper"), std::string::npos) << e.what();
  e = expect_error([&] {
    compile_text(diagram(R"({"name": "ss", "type": "StateSpace", "params": {"A": [[0, 1], [0, 0]], "B": [[1], [1], [1]], "C": [[1, 0]]}})", ""));
  });
  EXPECT_EQ(e.where().parameter, "B") << e.what();
  EXPECT_NE(e.message().find("3x1"), std::string::npos) << e.what();
  e = expect_error([&] {
    compile_text(diagram(R"({"name": "ss", "type": "StateSpace", "params": {"A": -1, "B": 1, "C": 1, "D": 1}},
                            {"name": "g", "type": "Gain"})",
                         R"({"from": "ss", "to": "g"}, {"from": "g", "to": "ss"})"));
  });
  EXPECT_NE(e.message().find("algebraic loop"), std::string::npos) << e.what();
}

TEST(Continuous, RunFailuresNameTheBlockAndTime) {
  // x' = x^2 from x = 1.05 blows up at t = 1/1.05 = 0.952: no step above 1e-12 meets the tolerance.
  Simulator blowup(compile_text(diagram(
      R"({"name": "x", "type": "Integrator", "params": {"initial": 1.05}}, {"name": "sq", "type": "Product"})",
      R"({"from": "x", "to": ["sq.in1", "sq.in2"]}, {"from": "sq", "to": "x"})", R"({"dt": 0.1, "t_final": 2})")));
  RunResult r = blowup.run();
  ASSERT_FALSE(r.completed);
  ASSERT_TRUE(r.failure);
  EXPECT_NE(std::string(r.failure->what()).find("cannot meet its tolerances"), std::string::npos) << r.failure->what();
  EXPECT_EQ(r.steps_run, 10);  // t = 0 .. 0.9 ran; the failure is in [0.9, 1.0]
  // A derivative that is not finite: 1/t at t = 0.
  Simulator inf(compile_text(diagram(
      R"({"name": "t", "type": "Clock"}, {"name": "inv", "type": "MathFunction", "params": {"function": "reciprocal"}},
         {"name": "x", "type": "Integrator"})",
      R"({"from": "t", "to": "inv"}, {"from": "inv", "to": "x"})", R"({"dt": 0.1, "t_final": 1, "solver": "ode4"})")));
  r = inf.run();
  ASSERT_FALSE(r.completed);
  EXPECT_EQ(r.failure->where().block, "x") << r.failure->what();
  EXPECT_NE(std::string(r.failure->what()).find("not finite"), std::string::npos) << r.failure->what();
}

TEST(Continuous, ANonFiniteDerivativeNamesTheFirstIntegratedBlockAndItsFirstSuchState) {
  // At t = 0: a' = [1, 1/t] = [1, inf] and b' = (1/t) * 0 = nan. x' is tested once after every
  // block has written its part: the message still names the first integrated block in the
  // program's order with a derivative that is not finite, and that block's first such state.
  const std::string sources = R"({"name": "t", "type": "Clock"},
      {"name": "inv", "type": "MathFunction", "params": {"function": "reciprocal"}},
      {"name": "one", "type": "Constant", "params": {"value": 1}}, {"name": "mux", "type": "Mux", "params": {"inputs": 2}},
      {"name": "zero", "type": "Constant", "params": {"value": 0}}, {"name": "p", "type": "Product"}, )";
  const std::string a = R"({"name": "a", "type": "Integrator", "params": {"initial": [0, 0]}})";
  const std::string b = R"({"name": "b", "type": "Integrator"})";
  const std::string links = R"({"from": "t", "to": "inv"}, {"from": "one", "to": "mux.in1"}, {"from": "inv", "to": "mux.in2"},
      {"from": "mux", "to": "a"}, {"from": "inv", "to": "p.in1"}, {"from": "zero", "to": "p.in2"}, {"from": "p", "to": "b"})";
  const std::string simulation = R"({"dt": 0.1, "t_final": 1, "solver": "ode4"})";
  Simulator a_first(compile_text(diagram(sources + a + ", " + b, links, simulation)));
  RunResult r = a_first.run();
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->where().block, "a") << r.failure->what();
  EXPECT_NE(std::string(r.failure->what()).find("the derivative of state 2 is inf at step 0 (t = 0): not finite"), std::string::npos)
      << r.failure->what();
  Simulator b_first(compile_text(diagram(sources + b + ", " + a, links, simulation)));
  r = b_first.run();
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->where().block, "b") << r.failure->what();
  EXPECT_NE(std::string(r.failure->what()).find("the derivative of state 1 is nan at step 0 (t = 0): not finite"), std::string::npos)
      << r.failure->what();
}

TEST(Continuous, AToleranceFailureNamesTheStatesWhoseErrorDominates) {
  // x' = x^2 from 1 blows up at t = 1; beside it a quiet y' = -y that meets any tolerance. Both
  // variable-step solvers stop near t = 1 and name the state whose weighted error is largest.
  for (const char* solver : {"ode45", "cvode"}) {
    SCOPED_TRACE(solver);
    Simulator sim(compile_text(diagram(
        R"({"name": "y", "type": "Integrator", "params": {"initial": 1}}, {"name": "minus", "type": "Gain", "params": {"gain": -1}},
           {"name": "x", "type": "Integrator", "params": {"initial": [2, 1]}}, {"name": "sq", "type": "Product"},
           {"name": "zero", "type": "Gain", "params": {"gain": [[0, 0], [0, 1]], "multiplication": "matrix"}})",
        R"({"from": "y", "to": "minus"}, {"from": "minus", "to": "y"}, {"from": "x", "to": ["sq.in1", "sq.in2"]},
           {"from": "sq", "to": "zero"}, {"from": "zero", "to": "x"})",
        R"({"dt": 0.1, "t_final": 2, "solver": ")" + std::string(solver) + "\"}")));
    const RunResult r = sim.run();
    ASSERT_FALSE(r.completed);
    ASSERT_TRUE(r.failure);
    const std::string what = r.failure->what();
    EXPECT_EQ(r.failure->kind(), Error::Kind::RunFailed);
    EXPECT_EQ(r.failure->where().block, "x") << what;
    EXPECT_EQ(r.failure->where().type, "Integrator") << what;
    EXPECT_EQ(r.failure->where().file, "test.json") << what;
    EXPECT_NE(what.find("cannot meet its tolerances"), std::string::npos) << what;
    EXPECT_NE(what.find(" near t = "), std::string::npos) << what;
    EXPECT_NE(what.find("the error is largest in state 2 of 'x' (Integrator)"), std::string::npos) << what;
    EXPECT_EQ(what.find("'y'"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace blockrun::testing
