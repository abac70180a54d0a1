// Triggered subsystems (docs/diagram-format.md#events): a sample-and-hold of a sine at a pulse's
// rising edges, located under ode45 and tested at the grid times under ode4; a sink inside as an
// event log (fewer or more rows than the steps, CSV and MAT); trigger with enable; the refusals.
#include <cmath>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

using blockrun::test::vec;

// u = sin(2 t) sampled by the subsystem `hold` at the rising edges of a pulse of period 0.3,
// 50 % wide, from 0.05 (rising at 0.05, 0.35, 0.65, 0.95; falling at 0.2, 0.5, 0.8): out = the
// held value, int = its integral; `hold.log` logs u inside. dt = 0.1, t = 0..1.
std::string sample_and_hold(const std::string& solver, const std::string& extra_params = "",
                            const std::string& extra_blocks = "", const std::string& extra_links = "",
                            const std::string& pulse = R"("period": 0.3, "pulse_width": 50, "phase_delay": 0.05)") {
  return diagram(R"({"name": "u", "type": "Sine", "params": {"frequency": 2}},
    {"name": "pulse", "type": "PulseGenerator", "params": {)" + pulse + R"(}},
    {"name": "hold", "type": "Subsystem", "params": {"trigger": "rising")" + extra_params + R"(, "diagram": {
      "blocks": [{"name": "in", "type": "Inport"}, {"name": "log", "type": "ToWorkspace"}, {"name": "y", "type": "Outport"}],
      "links": [{"from": "in", "to": ["y", "log"]}]}}},
    {"name": "int", "type": "Integrator"},
    {"name": "out", "type": "ToWorkspace"}, {"name": "area", "type": "ToWorkspace"})" + extra_blocks,
                 R"({"from": "u", "to": "hold.in"}, {"from": "pulse", "to": "hold.trigger"},
                    {"from": "hold.y", "to": ["out", "int"]}, {"from": "int", "to": "area"})" + extra_links,
                 R"({"dt": 0.1, "t_final": 1, "solver": ")" + solver + R"(", "rtol": 1e-10, "atol": 1e-12})");
}

std::string fixed_step(std::string text) {  // rtol and atol are for the variable-step solvers
  const std::string tolerances = R"(, "rtol": 1e-10, "atol": 1e-12)";
  text.erase(text.find(tolerances), tolerances.size());
  return text;
}

TEST(TriggeredSubsystem, SampleAndHoldUnderOde45RunsAtTheLocatedRisingEdges) {
  Simulator sim(compile_text(sample_and_hold("ode45")));
  const RunResult result = sim.run();
  ASSERT_TRUE(result.completed);
  // Inside: one row per trigger, at its exact time, with u there.
  const Eigen::MatrixXd inner = sim.log("hold.log");
  ASSERT_EQ(inner.rows(), 4);
  const double edges[] = {0.05, 0.35, 0.65, 0.95};
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(inner(r, 0), edges[r], 1e-15);
    EXPECT_NEAR(inner(r, 1), std::sin(2 * edges[r]), 1e-14);
  }
  // Outside, at the grid times: zeros before the first edge, then the last sample held.
  const double s1 = std::sin(0.1), s2 = std::sin(0.7), s3 = std::sin(1.3), s4 = std::sin(1.9);
  const Eigen::VectorXd expected = vec({0, s1, s1, s1, s2, s2, s2, s3, s3, s3, s4});
  const Eigen::MatrixXd out = sim.log("out");
  ASSERT_EQ(out.rows(), 11);
  EXPECT_LE((out.col(1) - expected).cwiseAbs().maxCoeff(), 1e-14);
  // The integral of the held value: 0.3 s of each of the first three, 0.05 s of the fourth.
  EXPECT_NEAR(sim.log("area")(10, 1), 0.3 * (s1 + s2 + s3) + 0.05 * s4, 1e-9);
  // The event log: the pulse's edges and the subsystem's triggers.
  std::vector<std::pair<double, std::string>> triggers;
  for (const Event& e : result.events)
    if (e.event == "trigger") triggers.emplace_back(e.t, e.block + " " + e.detail);
  ASSERT_EQ(triggers.size(), 4u);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(triggers[r].first, edges[r], 1e-15);
    EXPECT_EQ(triggers[r].second, "hold trigger rising");
  }
}

TEST(TriggeredSubsystem, SampleAndHoldUnderOde4IsTestedAtTheGridTimes) {
  Simulator sim(compile_text(fixed_step(sample_and_hold("ode4"))));
  const RunResult result = sim.run();
  ASSERT_TRUE(result.completed);
  // The pulse on the grid: 0 1 0 0 1 0 0 1 0 0 1 (its falling edges at 0.2, 0.5, 0.8 are grid
  // times): rising from one grid time to the next at 0.1, 0.4, 0.7, 1.0.
  const Eigen::MatrixXd inner = sim.log("hold.log");
  const Eigen::VectorXd at = vec({1 * 0.1, 4 * 0.1, 7 * 0.1, 10 * 0.1});  // t_k = k dt, as the loop has them
  EXPECT_EQ(inner.col(0), at);
  EXPECT_EQ(inner.col(1), at.unaryExpr([](double t) { return std::sin(2 * t); }).eval());
  const double s1 = std::sin(2 * at(0)), s2 = std::sin(2 * at(1)), s3 = std::sin(2 * at(2)), s4 = std::sin(2 * at(3));
  EXPECT_EQ(sim.log("out").col(1), vec({0, s1, s1, s1, s2, s2, s2, s3, s3, s3, s4}));
  // ode4 integrates the held (constant over each step) value exactly.
  EXPECT_NEAR(sim.log("area")(10, 1), 0.3 * (s1 + s2 + s3), 1e-14);
  int triggers = 0;
  for (const Event& e : result.events) triggers += e.event == "trigger";
  EXPECT_EQ(triggers, 4);
}

TEST(TriggeredSubsystem, ASinkInsideIsAnEventLogWithMoreRowsThanSteps) {
  // A pulse of period 0.03 s: rising edges at 0.005 + 0.03 n, 34 of them in 1 s, 11 grid times.
  const std::string text = sample_and_hold("ode45", "", "", "", R"("period": 0.03, "pulse_width": 50, "phase_delay": 0.005)");
  for (LogFormat format : {LogFormat::Csv, LogFormat::Mat}) {
    SCOPED_TRACE(format == LogFormat::Csv ? "csv" : "mat");
    TempDir dir;
    Simulator sim(compile_text(text));
    RunOptions options;
    options.out_dir = dir.path();
    options.keep_logs_in_memory = true;
    options.log_format = format;
    ASSERT_TRUE(sim.run(options).completed);
    const Eigen::MatrixXd inner = sim.log("hold.log");
    ASSERT_EQ(inner.rows(), 34);
    for (int r = 0; r < 34; ++r) {
      EXPECT_NEAR(inner(r, 0), 0.005 + 0.03 * r, 1e-14);
      EXPECT_NEAR(inner(r, 1), std::sin(2 * inner(r, 0)), 1e-14);
    }
    if (format == LogFormat::Csv) EXPECT_EQ(read_lines(dir.path() / "hold.log.csv").size(), 35u);
    else EXPECT_TRUE(fs::exists(dir.path() / "hold.log.mat"));
  }
}

TEST(TriggeredSubsystem, TriggerWithEnableRunsAtTriggersWhileEnabled) {
  // enable: a Step from 0 to 1 at 0.5, so only the edges at 0.65 and 0.95 run it.
  const std::string text = sample_and_hold("ode45", R"(, "enable": true)", R"(, {"name": "en", "type": "Step", "params": {"time": 0.5}})",
                                           R"(, {"from": "en", "to": "hold.enable"})");
  Simulator sim(compile_text(text));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd inner = sim.log("hold.log");
  ASSERT_EQ(inner.rows(), 2);
  EXPECT_NEAR(inner(0, 0), 0.65, 1e-15);
  EXPECT_NEAR(inner(1, 0), 0.95, 1e-15);
  const double s3 = std::sin(1.3), s4 = std::sin(1.9);
  EXPECT_LE((sim.log("out").col(1) - vec({0, 0, 0, 0, 0, 0, 0, s3, s3, s3, s4})).cwiseAbs().maxCoeff(), 1e-14);
  // The gate's inputs: trigger, then enable.
  const Program p = compile_text(text);
  const Block& gate = *p.blocks()[p.groups()[0].begin].block;
  ASSERT_EQ(gate.input_count(), 2);
  EXPECT_EQ(gate.input_port(0).name, "trigger");
  EXPECT_EQ(gate.input_port(1).name, "enable");
}

TEST(TriggeredSubsystem, FallingAndEither) {
  // Under ode4 the pulse on the grid is 0 1 0 0 1 0 0 1 0 0 1: falling at 0.2, 0.5, 0.8.
  for (const auto& [direction, times] : {std::pair<std::string, Eigen::VectorXd>{"falling", vec({2 * 0.1, 5 * 0.1, 8 * 0.1})},
                                         {"either", vec({1 * 0.1, 2 * 0.1, 4 * 0.1, 5 * 0.1, 7 * 0.1, 8 * 0.1, 10 * 0.1})}}) {
    SCOPED_TRACE(direction);
    std::string text = fixed_step(sample_and_hold("ode4"));
    text.replace(text.find("\"rising\""), 8, "\"" + direction + "\"");
    Simulator sim(compile_text(text));
    ASSERT_TRUE(sim.run().completed);
    EXPECT_EQ(sim.log("hold.log").col(0), times);
  }
}

std::string refusal(const std::string& text) { return expect_error([&] { compile_text(text); }).what(); }

TEST(TriggeredSubsystem, Refusals) {
  const std::string good = sample_and_hold("ode45");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  std::string m = refusal(with(R"("trigger": "rising")", R"("trigger": "risng")"));
  EXPECT_NE(m.find("'risng' is not a choice (rising, falling, either)"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'rising'?"), std::string::npos) << m;
  EXPECT_NE(m.find("hold"), std::string::npos) << m;
  m = refusal(with(R"("trigger": "rising")", R"("trigger": true)"));
  EXPECT_NE(m.find("expected one of: rising, falling, either; found true"), std::string::npos) << m;
  m = refusal(with(R"({"name": "log", "type": "ToWorkspace"})", R"({"name": "log", "type": "ToWorkspace", "sample_time": 0.2})"));
  EXPECT_NE(m.find("has a sample_time of its own inside the triggered subsystem 'hold'"), std::string::npos) << m;
  EXPECT_NE(m.find("hold/log"), std::string::npos) << m;
  m = refusal(with(R"({"name": "log", "type": "ToWorkspace"})", R"({"name": "log", "type": "Integrator"})"));
  EXPECT_NE(m.find("has continuous state inside the triggered subsystem 'hold'"), std::string::npos) << m;
  EXPECT_NE(m.find("hold/log"), std::string::npos) << m;
  m = refusal(with(R"({"from": "pulse", "to": "hold.trigger"},)", ""));
  EXPECT_NE(m.find("input is not connected"), std::string::npos) << m;
  EXPECT_NE(m.find("trigger"), std::string::npos) << m;
  m = refusal(with(R"("trigger": "rising")", R"("trigger": "rising", "enable": true, "on_enable": "reset")"));
  EXPECT_NE(m.find("'on_enable' has no use in a triggered subsystem"), std::string::npos) << m;
  m = refusal(with(R"({"name": "in", "type": "Inport"})", R"({"name": "in", "type": "Inport", "params": {"port": "trigger"}})"));
  EXPECT_NE(m.find("the Inport names its port 'trigger'"), std::string::npos) << m;
}

}  // namespace
}  // namespace blockrun::testing
