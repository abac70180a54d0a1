// Events (docs/diagram-format.md#events): time events stopped at exactly, zero-crossing functions
// located by the solvers' root finding, crossings at grid times, the event log (RunResult::events
// and DIR/events.csv), chattering, and the simulation keys' refusals.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A test block that watches its input: y = u, one zero-crossing function g = u (per element
// would be the same), in the direction of its `direction` parameter (+1, -1 or 0). With `flip`
// it is a sign block with a mode instead: y = -1 while its mode says u > 0, else +1, the mode set
// from u at major times only, so that x' = y about x = 0 chatters.
class Watcher final : public Block {
 public:
  static BlockInfo info() {
    return BlockInfo("TestWatcher", "test", "watches its input")
        .param(ParamSpec::integer("direction", 0, ""))
        .param(ParamSpec::integer("flip", 0, ""))
        .input("in", "")
        .output("out", "");
  }
  explicit Watcher(const Params& params)
      : Block(params),
        direction_(static_cast<Crossing>(params.integer("direction"))),
        flip_(params.integer("flip") != 0) {
    add_input("in");
    add_output("out");
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, {1, 1}); }
  void output(const Step& step) override {
    const double u = in(0)(0);
    if (!flip_) {
      out(0)(0) = u;
      return;
    }
    const bool positive = step.keep_modes ? positive_ : u > 0;
    out(0)(0) = positive ? -1 : 1;
  }
  int zero_crossing_count() const override { return 1; }
  void zero_crossings(const Step&, double* g) const override { g[0] = in(0)(0); }
  Crossing zero_crossing_direction(int) const override { return direction_; }
  std::string zero_crossing_name(int) const override { return "u"; }
  bool refresh_modes(const Step&) override {
    const bool was = positive_;
    positive_ = in(0)(0) > 0;
    return was != positive_;
  }

 private:
  Crossing direction_;
  bool flip_;
  bool positive_ = false;
};

const Registry& event_registry() {
  static const Registry registry = [] {
    Registry r = standard_registry();
    r.add<Watcher>();
    return r;
  }();
  return registry;
}

RunResult run_text(const std::string& text, Eigen::MatrixXd* log = nullptr, const RunOptions& options = {}) {
  Simulator sim(compile_text(text, {}, "events.json", event_registry()));
  RunResult r = sim.run(options);
  if (log) *log = sim.log("log");
  return r;
}

// x'' = step at 0.5005 s (between grid times 0.50 and 0.51): x(1) = (1 - 0.5005)^2 / 2.
std::string step_twice(const std::string& solver, const std::string& zero_crossing = "",
                       const std::string& tolerances = R"(, "rtol": 1e-10, "atol": 1e-12)") {
  return diagram(R"({"name": "s", "type": "Step", "params": {"time": 0.5005}},
                    {"name": "i1", "type": "Integrator"}, {"name": "i2", "type": "Integrator"},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "s", "to": "i1"}, {"from": "i1", "to": "i2"}, {"from": "i2", "to": "log"})",
                 R"({"dt": 0.01, "t_final": 1, "solver": ")" + solver + "\"" + tolerances + zero_crossing + "}");
}

TEST(CrossingWatch, FollowsTheRuleAndCountsAZeroALocatedEventLeftOnce) {
  CrossingWatch w;
  EXPECT_EQ(w.see(-1, false), 0);  // nothing to compare with yet
  EXPECT_EQ(w.see(0, true), 1);    // located: from < 0 to >= 0, rising
  EXPECT_EQ(w.see(2, false), 0);   // leaving 0 on the side it came to: the same crossing
  EXPECT_EQ(w.see(0, true), -1);   // from > 0 to <= 0: falling
  EXPECT_EQ(w.see(0, false), 0);
  EXPECT_EQ(w.see(-3, false), 0);  // still the falling crossing that reached 0
  EXPECT_EQ(w.see(5, false), 1);
  CrossingWatch bounce;  // at a located event the rule holds: the root finder saw the change
  bounce.see(1, false);
  EXPECT_EQ(bounce.see(0, true), -1);
  EXPECT_EQ(bounce.see(-1e-15, true), -1);
  CrossingWatch grid;  // tested at grid times: the rule to the letter, -1, 0, 1 crosses twice
  grid.see(-1, false);
  EXPECT_EQ(grid.see(0, false), 1);
  EXPECT_EQ(grid.see(1, false), 1);
  CrossingWatch sitting;  // a value that starts at 0 and then moves crosses, as the rule says
  sitting.see(0, false);
  EXPECT_EQ(sitting.see(1, false), 1);
  sitting.forget();
  sitting.see(0, false);
  EXPECT_EQ(sitting.see(-1, false), -1);
  EXPECT_TRUE(watched(Crossing::Either, -1));
  EXPECT_FALSE(watched(Crossing::Rising, -1));
  EXPECT_FALSE(watched(Crossing::Falling, 0));
}

TEST(Events, AStepBetweenGridTimesIsIntegratedExactly) {
  const double exact = 0.4995 * 0.4995 / 2;
  for (const char* solver : {"ode45", "cvode"}) {
    Eigen::MatrixXd log;
    const RunResult r = run_text(step_twice(solver), &log);
    ASSERT_TRUE(r.completed) << solver;
    EXPECT_NEAR(log(log.rows() - 1, 1), exact, 1e-9) << solver;
    ASSERT_EQ(r.events.size(), 1u) << solver;
    EXPECT_EQ(r.events[0].t, 0.5005);
    EXPECT_EQ(r.events[0].block, "s");
    EXPECT_EQ(r.events[0].event, "time");
    EXPECT_EQ(r.events[0].detail, "step");
  }
}

TEST(Events, WithoutZeroCrossingTheStepIsSeenAtTheNextGridTime) {
  // Section 3.1: the Step holds over [0.50, 0.51] and jumps at 0.51: x(1) = 0.49^2 / 2.
  for (const char* solver : {"ode45", "cvode"}) {
    Eigen::MatrixXd log;
    const RunResult r = run_text(step_twice(solver, R"(, "zero_crossing": false)"), &log);
    ASSERT_TRUE(r.completed);
    EXPECT_NEAR(log(log.rows() - 1, 1), 0.49 * 0.49 / 2, 1e-9) << solver;
    EXPECT_TRUE(r.events.empty());
  }
}

TEST(Events, AFixedStepSolverLocatesNothing) {
  Eigen::MatrixXd log;
  const RunResult r = run_text(step_twice("ode4", "", ""), &log);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  EXPECT_NEAR(log(log.rows() - 1, 1), 0.49 * 0.49 / 2, 1e-12);
  EXPECT_TRUE(r.events.empty());
}

// x' = 1 from -0.55: x crosses 0 at t = 0.55, between grid times 0.5 and 0.6.
std::string ramp_through_zero(const std::string& direction, const std::string& solver = "ode45") {
  return diagram(R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                    {"name": "x", "type": "Integrator", "params": {"initial": -0.55}},
                    {"name": "w", "type": "TestWatcher", "params": {"direction": )" + direction + R"(}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "one", "to": "x"}, {"from": "x", "to": "w"}, {"from": "w", "to": "log"})",
                 R"({"dt": 0.1, "t_final": 1, "solver": ")" + solver + R"("})");
}

TEST(Events, ACrossingIsLocatedBetweenGridTimesInTheDirectionWatched) {
  for (const char* solver : {"ode45", "cvode"}) {
    const RunResult rising = run_text(ramp_through_zero("1", solver));
    ASSERT_TRUE(rising.completed);
    ASSERT_EQ(rising.events.size(), 1u) << solver;
    EXPECT_NEAR(rising.events[0].t, 0.55, 1e-12) << solver;
    EXPECT_EQ(rising.events[0].block, "w");
    EXPECT_EQ(rising.events[0].event, "crossing");
    EXPECT_EQ(rising.events[0].detail, "u rising");
    EXPECT_EQ(run_text(ramp_through_zero("0", solver)).events.size(), 1u);
    EXPECT_TRUE(run_text(ramp_through_zero("-1", solver)).events.empty()) << "a falling function sees no rising crossing";
  }
}

TEST(Events, ACrossingIsLocatedInADiagramWithoutContinuousState) {
  // t - 0.55 from a Clock: no Integrator, yet the solver's root finding runs between grid times.
  const std::string text =
      diagram(R"({"name": "clock", "type": "Clock"}, {"name": "c", "type": "Constant", "params": {"value": 0.55}},
                 {"name": "d", "type": "Sum", "params": {"signs": "+-"}},
                 {"name": "w", "type": "TestWatcher", "params": {"direction": 1}}, {"name": "log", "type": "ToWorkspace"})",
              R"({"from": "clock", "to": "d.in1"}, {"from": "c", "to": "d.in2"}, {"from": "d", "to": "w"},
                 {"from": "w", "to": "log"})",
              R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  const RunResult r = run_text(text);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 0.55, 1e-12);
}

TEST(Events, TheEventLogIsWrittenBesideTheLogsAndOnlyWhenThereWereEvents) {
  TempDir dir;
  RunOptions options;
  options.out_dir = dir.path();
  const RunResult r = run_text(ramp_through_zero("1"), nullptr, options);
  ASSERT_TRUE(r.completed);
  const auto lines = read_lines(dir.path() / "events.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t,block,event,detail");
  EXPECT_EQ(lines[1].substr(lines[1].find(',')), ",w,crossing,u rising");
  EXPECT_NEAR(std::stod(lines[1]), 0.55, 1e-12);
  EXPECT_NE(std::find(r.files.begin(), r.files.end(), dir.path() / "events.csv"), r.files.end());

  TempDir quiet;
  options.out_dir = quiet.path();
  ASSERT_TRUE(run_text(ramp_through_zero("-1"), nullptr, options).completed);
  EXPECT_FALSE(fs::exists(quiet.path() / "events.csv"));
}

TEST(Events, ASignalThatJumpsAcrossZeroAtAGridTimeIsAnEventThere) {
  // A discrete Step jumping at the grid time 0.5: no solver step holds it, the grid test finds it.
  const std::string text =
      diagram(R"({"name": "s", "type": "Step", "params": {"time": 0.5, "before": -1, "after": 1}},
                 {"name": "w", "type": "TestWatcher", "params": {"direction": 1}},
                 {"name": "x", "type": "Integrator"}, {"name": "log", "type": "ToWorkspace"})",
              R"({"from": "s", "to": "w"}, {"from": "w", "to": "x"}, {"from": "x", "to": "log"})",
              R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  Eigen::MatrixXd log;
  const RunResult r = run_text(text, &log);
  ASSERT_TRUE(r.completed);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 0.5);
  EXPECT_EQ(r.events[0].event, "crossing");
  EXPECT_NEAR(log(log.rows() - 1, 1), 0.0, 1e-9);  // -0.5 then +0.5
}

// x' = -sign(x) from 0.1 with the sign's mode kept between events: x reaches 0 at t = 0.1 and
// then every step crosses it again (a sliding mode), events ever closer together.
std::string chattering(const std::string& extra = "") {
  return diagram(R"({"name": "x", "type": "Integrator", "params": {"initial": 0.1}},
                    {"name": "sign", "type": "TestWatcher", "params": {"flip": 1}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "x", "to": ["sign", "log"]}, {"from": "sign", "to": "x"})",
                 R"({"dt": 0.1, "t_final": 1, "solver": "ode45")" + extra + "}");
}

TEST(Events, ChatteringStopsTheRunNamingTheBlockTheTimeAndTheKey) {
  const RunResult r = run_text(chattering());
  ASSERT_FALSE(r.completed);
  ASSERT_TRUE(r.failure);
  const std::string message = r.failure->what();
  EXPECT_NE(message.find("more than 1000 events in a row"), std::string::npos) << message;
  EXPECT_NE(message.find("chattering"), std::string::npos) << message;
  EXPECT_NE(message.find("'sign' (TestWatcher)"), std::string::npos) << message;
  EXPECT_NE(message.find("t = 0.1"), std::string::npos) << message;
  EXPECT_NE(std::string(r.failure->hint()).find("simulation.max_consecutive_events"), std::string::npos);
  EXPECT_EQ(r.failure->where().block, "sign");
  EXPECT_GT(r.events.size(), 1000u);  // the log up to the failure is kept

  const RunResult sooner = run_text(chattering(R"(, "max_consecutive_events": 5)"));
  ASSERT_TRUE(sooner.failure);
  EXPECT_NE(std::string(sooner.failure->what()).find("more than 5 events in a row"), std::string::npos);
  EXPECT_LT(sooner.events.size(), 20u);
}

TEST(Events, TheSimulationKeysAreRefusedWhenTheyMeanNothing) {
  const auto refusal = [](const std::string& simulation) {
    return std::string(expect_error([&] { compile_text(diagram(R"({"name": "c", "type": "Constant"})", "", simulation)); }).what());
  };
  std::string m = refusal(R"({"dt": 0.1, "t_final": 1, "solver": "ode4", "zero_crossing": true})");
  EXPECT_NE(m.find("simulation.zero_crossing has no use with the solver 'ode4'"), std::string::npos) << m;
  EXPECT_NE(m.find(":1:"), std::string::npos) << m;
  m = refusal(R"({"dt": 0.1, "t_final": 1, "solver": "ode45", "zero_crossing": "yes"})");
  EXPECT_NE(m.find("simulation.zero_crossing must be true or false, found \"yes\""), std::string::npos) << m;
  for (const char* bad : {"0", "1.5", "-3", "\"many\""}) {
    m = refusal(std::string(R"({"dt": 0.1, "t_final": 1, "max_consecutive_events": )") + bad + "}");
    EXPECT_NE(m.find("simulation.max_consecutive_events must be a whole number >= 1"), std::string::npos) << bad << ": " << m;
  }
}

}  // namespace
}  // namespace blockrun::testing
