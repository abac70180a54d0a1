// The Integrator's reset, external initial condition, state port and limits under events
// (docs/diagram-format.md#events): on its own in the harness (each output call is a major time)
// and in small diagrams, against hand-worked values; and the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "blockrun.hpp"
#include "engine/testing/block_harness.hpp"

namespace blockrun {
namespace {

Eigen::MatrixXd one_by_one(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

// Each case: the reset input at k = 0, 1, 2, ..., the state set by hand before each output (as
// if integrated), and whether the output there shows the reset value 5.
struct ResetCase {
  const char* reset;
  std::vector<double> input;
  std::vector<bool> resets;
};

TEST(IntegratorReset, EdgesAreTestedAgainstTheLastMajorTime) {
  const std::vector<ResetCase> cases = {
      // rising: < 0 to >= 0, or 0 to > 0; nothing at the first time (nothing to compare with).
      {"rising", {-1, 0, 1, 2, -1, 1, 1}, {false, true, true, false, false, true, false}},
      // falling: > 0 to <= 0, or 0 to < 0.
      {"falling", {1, 0, -1, 1, 2, -3, -3}, {false, true, true, false, false, true, false}},
      {"either", {-1, 1, -1, -1, 0, 0, 2}, {false, true, true, false, true, false, true}},
  };
  for (const ResetCase& c : cases) {
    BlockHarness h(standard_registry(), "Integrator", {{"initial", 5}, {"reset", c.reset}}, {{1, 1}, {1, 1}});
    EXPECT_FALSE(h.block().input_port(0).feedthrough);
    EXPECT_TRUE(h.block().input_port(1).feedthrough);  // out shows the reset at once
    for (std::size_t k = 0; k < c.input.size(); ++k) {
      h.set_state(Eigen::VectorXd::Constant(1, 7.5));  // somewhere else than 5
      h.set_input(1, one_by_one(c.input[k]));
      EXPECT_EQ(h.output()(0), c.resets[k] ? 5.0 : 7.5) << c.reset << " at k = " << k;
      EXPECT_EQ(h.state()(0), c.resets[k] ? 5.0 : 7.5) << c.reset << " at k = " << k;
      h.update();
    }
  }
}

TEST(IntegratorReset, LevelHoldsTheInitialValueWhileTheInputIsNotZero) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", {1, 2}}, {"reset", "level"}}, {{2, 1}, {2, 1}});
  h.set_input(0, Eigen::Vector2d(3, 4));
  h.set_input(1, Eigen::Vector2d(0, 0));
  h.set_state(Eigen::Vector2d(6, 7));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(6, 7)));
  EXPECT_EQ(h.derivatives(), Eigen::VectorXd(Eigen::Vector2d(3, 4)));
  h.update();
  h.set_input(1, Eigen::Vector2d(0, -0.5));  // element 2 held: back to 2, x' = 0
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(6, 2)));
  EXPECT_EQ(h.derivatives(), Eigen::VectorXd(Eigen::Vector2d(3, 0)));
  h.update();
  h.set_input(1, Eigen::Vector2d(2, 0));  // element 1 held, element 2 free again
  h.set_state(Eigen::Vector2d(6, 2.25));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(1, 2.25)));
  EXPECT_EQ(h.derivatives(), Eigen::VectorXd(Eigen::Vector2d(0, 4)));
}

TEST(IntegratorReset, AScalarResetResetsEveryElement) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", {1, 2}}, {"reset", "rising"}}, {{2, 1}, {1, 1}});
  h.set_input(1, one_by_one(-1));
  h.output();
  h.update();
  h.set_state(Eigen::Vector2d(8, 9));
  h.set_input(1, one_by_one(1));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(1, 2)));
}

TEST(IntegratorReset, ExternalX0IsReadAtTheStartAndAtEveryResetClampedIntoTheLimits) {
  BlockHarness h(standard_registry(), "Integrator",
                 {{"initial_source", "external"}, {"reset", "rising"}, {"lower", -1}, {"upper", 2}},
                 {{1, 1}, {1, 1}, {1, 1}});
  EXPECT_EQ(h.block().input_port(2).name, "x0");
  EXPECT_TRUE(h.block().input_port(2).feedthrough);
  h.set_input(1, one_by_one(-1));
  h.set_input(2, one_by_one(1.5));
  EXPECT_EQ(h.output()(0), 1.5);  // x(t_start) = x0
  h.update();
  h.set_state(Eigen::VectorXd::Constant(1, 0.25));
  h.set_input(2, one_by_one(-4));  // not read without a reset
  EXPECT_EQ(h.output()(0), 0.25);
  h.update();
  h.set_input(1, one_by_one(1));  // rising: x := x0 = 7, clamped to the upper limit 2
  h.set_input(2, one_by_one(7));
  EXPECT_EQ(h.output()(0), 2.0);
  EXPECT_EQ(h.state()(0), 2.0);
}

TEST(IntegratorReset, TheStatePortIsAStateOutput) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", 3}, {"state_port", true}}, {{1, 1}});
  ASSERT_EQ(h.block().output_count(), 2);
  EXPECT_EQ(h.block().output_port(1).name, "state");
  EXPECT_TRUE(h.block().output_port(1).from_state);
  EXPECT_FALSE(h.block().output_port(0).from_state);
  EXPECT_EQ(h.output_size(1), (Size{1, 1}));
  h.set_state(Eigen::VectorXd::Constant(1, -2.5));
  double value = 0;
  h.block().state_output(1, Signal(&value, 1, 1));
  EXPECT_EQ(value, -2.5);
}

// ---- in diagrams ---------------------------------------------------------------------------

// x' = 1 from 0, reset (rising) by a Step at 0.35 s: under ode4 (nothing located) the reset is
// tested at the grid times and happens at t = 0.4, the first grid time after the step, so x(1) =
// 0.6; under ode45 with zero crossing the Step's time event is located and x(1) = 0.65.
std::string reset_by_step(const std::string& solver) {
  return R"({"blockrun": 1, "name": "t", "simulation": {"dt": 0.1, "t_final": 1, "solver": ")" + solver + R"("},
    "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}},
               {"name": "s", "type": "Step", "params": {"time": 0.35, "before": -1, "after": 1}},
               {"name": "x", "type": "Integrator", "params": {"reset": "rising"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "one", "to": "x.in"}, {"from": "s", "to": "x.reset"}, {"from": "x", "to": "log"}]})";
}

TEST(IntegratorReset, WithoutLocatingTheResetIsTestedAtGridTimes) {
  auto model = load_diagram_text(reset_by_step("ode4"), "t.json", standard_registry());
  Simulator sim(compile(*model, standard_registry(), {}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed);
  const Eigen::MatrixXd log = sim.logs().get("log").matrix();
  EXPECT_NEAR(log(3, 1), 0.3, 1e-12);  // t = 0.3
  EXPECT_EQ(log(4, 1), 0.0);           // t = 0.4: reset, before phase 1 uses the output
  EXPECT_NEAR(log(10, 1), 0.6, 1e-12);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 0.4, 1e-15);
  EXPECT_EQ(r.events[0].block, "x");
  EXPECT_EQ(r.events[0].event, "reset");
  EXPECT_EQ(r.events[0].detail, "reset rising");
}

TEST(IntegratorReset, UnderZeroCrossingTheResetHappensAtTheLocatedTime) {
  auto model = load_diagram_text(reset_by_step("ode45"), "t.json", standard_registry());
  Simulator sim(compile(*model, standard_registry(), {}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed);
  const Eigen::MatrixXd log = sim.logs().get("log").matrix();
  EXPECT_NEAR(log(4, 1), 0.05, 1e-12);  // t = 0.4, 0.05 s after the reset at 0.35
  EXPECT_NEAR(log(10, 1), 0.65, 1e-12);
  bool reset = false;
  for (const Event& e : r.events)
    if (e.block == "x" && e.event == "reset") {
      EXPECT_NEAR(e.t, 0.35, 1e-14);
      EXPECT_EQ(e.detail, "reset rising");
      reset = true;
    }
  EXPECT_TRUE(reset);
}

// x' = 1 from 0, reset level by s1 - s2 (Steps at 0.35 and 0.62): held at 0 while it is 1.
// Under ode45 both edges are time events located exactly: x(1) = 1 - 0.62 = 0.38. Under ode4 the
// input is seen at the grid times: held from 0.4 through 0.6, free from 0.7: x(1) = 0.3.
std::string level_reset(const std::string& solver) {
  return R"({"blockrun": 1, "name": "t", "simulation": {"dt": 0.1, "t_final": 1, "solver": ")" + solver + R"("},
    "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}},
               {"name": "s1", "type": "Step", "params": {"time": 0.35}},
               {"name": "s2", "type": "Step", "params": {"time": 0.62}},
               {"name": "r", "type": "Sum", "params": {"signs": "+-"}},
               {"name": "x", "type": "Integrator", "params": {"reset": "level"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "one", "to": "x.in"}, {"from": "s1", "to": "r.in1"}, {"from": "s2", "to": "r.in2"},
              {"from": "r", "to": "x.reset"}, {"from": "x", "to": "log"}]})";
}

TEST(IntegratorReset, LevelUnderZeroCrossingAndAtGridTimes) {
  for (const auto& [solver, expected] : {std::pair<std::string, double>{"ode45", 0.38}, {"ode4", 0.3}}) {
    auto model = load_diagram_text(level_reset(solver), "t.json", standard_registry());
    Simulator sim(compile(*model, standard_registry(), {}));
    const RunResult r = sim.run();
    ASSERT_TRUE(r.completed) << solver;
    const Eigen::MatrixXd log = sim.logs().get("log").matrix();
    EXPECT_NEAR(log(10, 1), expected, 1e-12) << solver;
    EXPECT_EQ(log(5, 1), 0.0) << solver;  // t = 0.5: held
    std::vector<std::string> resets;
    for (const Event& e : r.events)
      if (e.block == "x") resets.push_back(e.detail + " at " + std::to_string(e.t));
    const std::vector<std::string> want =
        solver == "ode45" ? std::vector<std::string>{"reset rising at 0.350000", "reset falling at 0.620000"}
                          : std::vector<std::string>{"reset rising at 0.400000", "reset falling at 0.700000"};
    EXPECT_EQ(resets, want) << solver;
  }
}

// x' = u = 1 - t from 0 with upper limit 0.3, under ode45 with zero crossing: x = t - t^2/2
// reaches the limit at t_1 = 1 - sqrt(0.4), stays there (x' = 0) until u changes sign at t = 1,
// then x = 0.3 - (t - 1)^2/2: x(2) = -0.2. Both times are located.
TEST(IntegratorReset, UnderZeroCrossingALimitIsLocatedAndReleasedWhenTheRateReverses) {
  const std::string json = R"({"blockrun": 1, "name": "t", "simulation": {"dt": 0.1, "t_final": 2, "solver": "ode45",
      "rtol": 1e-10, "atol": 1e-12},
    "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}},
               {"name": "c", "type": "Clock"},
               {"name": "u", "type": "Sum", "params": {"signs": "+-"}},
               {"name": "x", "type": "Integrator", "params": {"upper": 0.3}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "one", "to": "u.in1"}, {"from": "c", "to": "u.in2"}, {"from": "u", "to": "x.in"},
              {"from": "x", "to": "log"}]})";
  auto model = load_diagram_text(json, "t.json", standard_registry());
  Simulator sim(compile(*model, standard_registry(), {}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed) << r.failure->what();
  const Eigen::MatrixXd log = sim.logs().get("log").matrix();
  EXPECT_NEAR(log(5, 1), 0.3, 1e-12);   // t = 0.5: on the limit
  EXPECT_NEAR(log(15, 1), 0.3 - 0.125, 1e-9);
  EXPECT_NEAR(log(20, 1), -0.2, 1e-9);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, 1 - std::sqrt(0.4), 1e-9);
  EXPECT_EQ(r.events[0].detail, "x - upper rising");
  EXPECT_NEAR(r.events[1].t, 1.0, 1e-9);
  EXPECT_EQ(r.events[1].detail, "u falling");
}

// Without zero crossing the limits behave as before: clamped after each solver step.
TEST(IntegratorReset, WithoutZeroCrossingTheLimitIsClampedAsBefore) {
  const std::string json = R"({"blockrun": 1, "name": "t", "simulation": {"dt": 0.1, "t_final": 2, "solver": "ode45",
      "rtol": 1e-10, "atol": 1e-12, "zero_crossing": false},
    "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}},
               {"name": "c", "type": "Clock"},
               {"name": "u", "type": "Sum", "params": {"signs": "+-"}},
               {"name": "x", "type": "Integrator", "params": {"upper": 0.3}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "one", "to": "u.in1"}, {"from": "c", "to": "u.in2"}, {"from": "u", "to": "x.in"},
              {"from": "x", "to": "log"}]})";
  auto model = load_diagram_text(json, "t.json", standard_registry());
  Simulator sim(compile(*model, standard_registry(), {}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed) << r.failure->what();
  EXPECT_TRUE(r.events.empty());
  EXPECT_NEAR(sim.logs().get("log").matrix()(20, 1), -0.2, 1e-6);
}

}  // namespace
}  // namespace blockrun
