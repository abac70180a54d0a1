// Enabled subsystems (docs/diagram-format.md#48-simulinks-common-blocks): held outputs, held or reset states, every phase skipped while
// disabled (a sink inside logs nothing), continuous states frozen, nested subsystems, a vector
// enable, the grouping in the execution order, and the refusals.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

using blockrun::test::vec;

// The enable signal from the clock: on at t = 2, 3 and from t = 6 on (dt = 1, t = 0..7).
// Inside: a counter (forward-Euler DiscreteIntegrator of 1 from 10), the clock echoed through a
// Gain, and a ToWorkspace of the counter.
std::string enabled_counter(const std::string& on_enable) {
  const std::string mode = on_enable.empty() ? "" : R"(, "on_enable": ")" + on_enable + "\"";
  return diagram(R"J(
    {"name": "clk", "type": "Clock"},
    {"name": "en", "type": "Fcn", "params": {"expression": "(u1 > 1.5)*(u1 < 3.5) + (u1 > 5.5)"}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true)J" + mode + R"J(, "diagram": {
      "blocks": [
        {"name": "u", "type": "Inport"},
        {"name": "one", "type": "Constant", "params": {"value": 1}},
        {"name": "count", "type": "DiscreteIntegrator", "params": {"initial": 10}},
        {"name": "echo", "type": "Gain", "params": {"gain": 1}},
        {"name": "log", "type": "ToWorkspace"},
        {"name": "y", "type": "Outport"},
        {"name": "t", "type": "Outport"}
      ],
      "links": [{"from": "one", "to": "count"}, {"from": "count", "to": ["y", "log"]},
                {"from": "u", "to": "echo"}, {"from": "echo", "to": "t"}]}}},
    {"name": "after", "type": "Gain", "params": {"gain": 1}},
    {"name": "ylog", "type": "ToWorkspace"},
    {"name": "tlog", "type": "ToWorkspace"})J",
                 R"({"from": "clk", "to": ["en", "sub.u"]}, {"from": "en", "to": "sub.enable"},
                    {"from": "sub.y", "to": "after"}, {"from": "after", "to": "ylog"}, {"from": "sub.t", "to": "tlog"})",
                 R"({"dt": 1, "t_final": 7})");
}

Eigen::VectorXd enabled_column(const Eigen::MatrixXd& log, int column) { return log.col(column); }

TEST(EnabledSubsystem, HeldStatesAndHeldOutputs) {
  for (const char* mode : {"", "held"}) {
    SCOPED_TRACE(mode);
    Simulator sim(compile_text(enabled_counter(mode)));
    ASSERT_TRUE(sim.run().completed);
    // Disabled at 0, 1 (zeros: never enabled yet), 4, 5 (the values of step 3); the counter
    // counts only enabled steps: 10, 11 at t = 2, 3, then 12, 13 at t = 6, 7.
    EXPECT_EQ(enabled_column(sim.log("ylog"), 1), vec({0, 0, 10, 11, 11, 11, 12, 13}));
    EXPECT_EQ(enabled_column(sim.log("tlog"), 1), vec({0, 0, 2, 3, 3, 3, 6, 7}));
    // The sink inside records only when its subsystem runs.
    const Eigen::MatrixXd inner = sim.log("sub.log");
    EXPECT_EQ(enabled_column(inner, 0), vec({2, 3, 6, 7}));
    EXPECT_EQ(enabled_column(inner, 1), vec({10, 11, 12, 13}));
  }
}

TEST(EnabledSubsystem, ResetStatesWhenEnabledAgain) {
  Simulator sim(compile_text(enabled_counter("reset")));
  ASSERT_TRUE(sim.run().completed);
  // Enabled again at t = 6: the counter restarts from its initial 10.
  EXPECT_EQ(enabled_column(sim.log("ylog"), 1), vec({0, 0, 10, 11, 11, 11, 10, 11}));
  EXPECT_EQ(enabled_column(sim.log("tlog"), 1), vec({0, 0, 2, 3, 3, 3, 6, 7}));
  // A second run starts afresh: disabled, zeros.
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(enabled_column(sim.log("ylog"), 1), vec({0, 0, 10, 11, 11, 11, 10, 11}));
}

TEST(EnabledSubsystem, ItsBlocksAreOneGroupInTheOrderGateFirstOutputsLast) {
  const Program p = compile_text(enabled_counter("held"));
  ASSERT_EQ(p.groups().size(), 1u);
  const ProgramGroup& g = p.groups()[0];
  const std::vector<std::string> order = order_of(p);
  EXPECT_EQ(order[g.begin], "sub");
  EXPECT_EQ(p.blocks()[g.begin].type, "Subsystem");
  EXPECT_EQ(g.end - g.begin, 7);  // the gate, one, count, echo, log, and the two outputs
  const std::vector<std::string> inside(order.begin() + g.begin, order.begin() + g.end);
  EXPECT_EQ(std::vector<std::string>(inside.end() - 2, inside.end()), (std::vector<std::string>{"sub/y", "sub/t"}));
  for (const char* path : {"sub/one", "sub/count", "sub/echo", "sub/log"})
    EXPECT_NE(std::find(inside.begin(), inside.end(), path), inside.end()) << path;
  // The enable's source runs before, the subsystem's readers after.
  EXPECT_LT(index_of(p, "en"), static_cast<std::size_t>(g.begin));
  EXPECT_GE(index_of(p, "after"), static_cast<std::size_t>(g.end));
}

// Integrator of 1 inside, enabled for t < 0.45 and t > 0.95 (dt = 0.1): the state is frozen at
// 0.5 (integrated over [0, 0.5]) while disabled, the output holds 0.4 (its value at the last
// enabled step, t = 0.4), and from t = 1 it goes on from 0.5 (held) or from 0 (reset).
std::string enabled_integrator(const std::string& solver, const std::string& on_enable) {
  return diagram(R"J(
    {"name": "clk", "type": "Clock"},
    {"name": "en", "type": "Fcn", "params": {"expression": "(u1 < 0.45) + (u1 > 0.95)"}},
    {"name": "one", "type": "Constant", "params": {"value": 1}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true, "on_enable": ")J" + on_enable + R"J(", "diagram": {
      "blocks": [{"name": "u", "type": "Inport"}, {"name": "x", "type": "Integrator"}, {"name": "y", "type": "Outport"}],
      "links": [{"from": "u", "to": "x"}, {"from": "x", "to": "y"}]}}},
    {"name": "log", "type": "ToWorkspace"})J",
                 R"({"from": "clk", "to": "en"}, {"from": "en", "to": "sub.enable"}, {"from": "one", "to": "sub.u"},
                    {"from": "sub", "to": "log"})",
                 R"({"dt": 0.1, "t_final": 1.5, "solver": ")" + solver + "\"}");
}

TEST(EnabledSubsystem, ContinuousStatesAreFrozenWhileDisabled) {
  for (const char* solver : {"ode1", "ode4", "ode45", "cvode"}) {
    for (const char* mode : {"held", "reset"}) {
      SCOPED_TRACE(std::string(solver) + " " + mode);
      Simulator sim(compile_text(enabled_integrator(solver, mode)));
      ASSERT_TRUE(sim.run().completed);
      const Eigen::MatrixXd m = sim.log("log");
      ASSERT_EQ(m.rows(), 16);
      const bool reset = std::string(mode) == "reset";
      for (int k = 0; k <= 15; ++k) {
        const double t = 0.1 * k;
        const double expected = k <= 4 ? t : k <= 9 ? 0.4 : (reset ? 0.0 : 0.5) + (t - 1.0);
        EXPECT_NEAR(m(k, 1), expected, 1e-9) << "t = " << t;
      }
    }
  }
}

// Outer enabled by a, inner (inside it, counting from 5, on_enable as given) by b:
// a = 1 1 0 1 1 1, b = 1 1 1 1 0 1 at t = 0..5. The inner one runs only while both are on; the
// outer one's disabling at t = 2 disables it too, so at t = 3 it is enabled again (and reset).
std::string enabled_nested(const std::string& inner_mode) {
  return diagram(R"J(
    {"name": "clk", "type": "Clock"},
    {"name": "a", "type": "Fcn", "params": {"expression": "(u1 < 1.5) + (u1 > 2.5)"}},
    {"name": "b", "type": "Fcn", "params": {"expression": "(u1 < 3.5) + (u1 > 4.5)"}},
    {"name": "outer", "type": "Subsystem", "params": {"enable": true, "diagram": {
      "blocks": [
        {"name": "b", "type": "Inport"},
        {"name": "inner", "type": "Subsystem", "params": {"enable": true, "on_enable": ")J" +
                 inner_mode + R"J(", "diagram": {
          "blocks": [{"name": "one", "type": "Constant", "params": {"value": 1}},
                     {"name": "count", "type": "DiscreteIntegrator", "params": {"initial": 5}},
                     {"name": "y", "type": "Outport"}],
          "links": [{"from": "one", "to": "count"}, {"from": "count", "to": "y"}]}}},
        {"name": "y", "type": "Outport"}],
      "links": [{"from": "b", "to": "inner.enable"}, {"from": "inner", "to": "y"}]}}},
    {"name": "log", "type": "ToWorkspace"})J",
                 R"({"from": "clk", "to": ["a", "b"]}, {"from": "a", "to": "outer.enable"}, {"from": "b", "to": "outer.b"},
                    {"from": "outer", "to": "log"})",
                 R"({"dt": 1, "t_final": 5})");
}

TEST(EnabledSubsystem, NestedOnesRunOnlyWhileBothAreEnabled) {
  {
    Simulator sim(compile_text(enabled_nested("reset")));
    ASSERT_EQ(sim.program().groups().size(), 2u);
    EXPECT_EQ(sim.program().groups()[1].parent, 0);
    ASSERT_TRUE(sim.run().completed);
    // 5, 6; held 6 (outer off); reset to 5 at t = 3; held 5 (inner off); reset to 5 at t = 5.
    EXPECT_EQ(enabled_column(sim.log("log"), 1), vec({5, 6, 6, 5, 5, 5}));
  }
  {
    Simulator sim(compile_text(enabled_nested("held")));
    ASSERT_TRUE(sim.run().completed);
    EXPECT_EQ(enabled_column(sim.log("log"), 1), vec({5, 6, 6, 7, 7, 8}));
  }
}

// With a sample_time of 2 steps (dt = 1) the enable is read at the subsystem's hits only, the even
// steps: on at the odd steps only, it never runs; on from t = 1.5, it runs at t = 2, 4, 6, its
// counter (forward Euler, T = 2, from 10) showing 10, 12, 14 and holding them between hits.
Eigen::VectorXd enabled_sampled(const std::string& expression) {
  Simulator sim(compile_text(diagram(R"J(
    {"name": "clk", "type": "Clock"},
    {"name": "en", "type": "Fcn", "params": {"expression": ")J" + expression + R"J("}},
    {"name": "sub", "type": "Subsystem", "sample_time": 2, "params": {"enable": true, "diagram": {"blocks": [
       {"name": "one", "type": "Constant", "params": {"value": 1}},
       {"name": "count", "type": "DiscreteIntegrator", "params": {"initial": 10}}, {"name": "y", "type": "Outport"}],
       "links": [{"from": "one", "to": "count"}, {"from": "count", "to": "y"}]}}},
    {"name": "log", "type": "ToWorkspace"})J",
                                     R"({"from": "clk", "to": "en"}, {"from": "en", "to": "sub.enable"}, {"from": "sub", "to": "log"})",
                                     R"({"dt": 1, "t_final": 7})")));
  EXPECT_TRUE(sim.run().completed);
  return sim.log("log").col(1);
}

TEST(EnabledSubsystem, WithASampleTimeItsEnableIsReadAtItsHits) {
  EXPECT_EQ(enabled_sampled("u1 - 2*floor(u1/2) > 0.5"), vec({0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(enabled_sampled("u1 > 1.5"), vec({0, 0, 10, 10, 12, 12, 14, 14}));
}

// A vector enable: the subsystem runs when any element is > 0 (Simulink's rule); NaN is not.
double enabled_by(const std::string& enable) {
  Simulator sim(compile_text(diagram(R"(
    {"name": "e", "type": "Constant", "params": {"value": )" + enable + R"(}},
    {"name": "c", "type": "Constant", "params": {"value": 3}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true, "diagram": {"blocks": [
       {"name": "u", "type": "Inport"}, {"name": "g", "type": "Gain", "params": {"gain": 2}}, {"name": "y", "type": "Outport"}],
       "links": [{"from": "u", "to": "g"}, {"from": "g", "to": "y"}]}}},
    {"name": "log", "type": "ToWorkspace"})",
                                     R"({"from": "e", "to": "sub.enable"}, {"from": "c", "to": "sub.u"}, {"from": "sub", "to": "log"})",
                                     R"({"dt": 1, "t_final": 0})")));
  EXPECT_TRUE(sim.run().completed);
  return sim.log("log")(0, 1);
}

TEST(EnabledSubsystem, AVectorEnableRunsItWhenAnyElementIsPositive) {
  EXPECT_EQ(enabled_by("[-1, 0, 2]"), 6.0);
  EXPECT_EQ(enabled_by("[-1, 0, 0]"), 0.0);
  EXPECT_EQ(enabled_by("1e-300"), 6.0);
  EXPECT_EQ(enabled_by("0"), 0.0);
  EXPECT_EQ(enabled_by("[[0, -2], [0, 0.5]]"), 6.0);
}

std::string enabled_sub_with(const std::string& params, const std::string& links) {
  return diagram(R"(
    {"name": "c", "type": "Constant", "params": {"value": 1}},
    {"name": "sub", "type": "Subsystem", "params": {)" + params + R"("diagram": {"blocks": [
       {"name": "u", "type": "Inport"}, {"name": "d", "type": "UnitDelay"}, {"name": "g", "type": "Gain"},
       {"name": "y", "type": "Outport"}, {"name": "z", "type": "Outport"}],
       "links": [{"from": "u", "to": "g"}, {"from": "g", "to": "z"}, {"from": "u", "to": "d"}, {"from": "d", "to": "y"}]}}},
    {"name": "k", "type": "Gain"},
    {"name": "log", "type": "ToWorkspace"})",
                 links);
}

TEST(EnabledSubsystem, Refusals) {
  const std::string plain = R"({"from": "c", "to": ["sub.u", "sub.enable"]}, {"from": "sub.y", "to": "log"})";
  auto refused = [](const std::string& text) { return expect_error([&] { compile_text(text); }); };
  {
    const Error e = refused(enabled_sub_with(R"("on_enable": "reset", )", R"({"from": "c", "to": "sub.u"})"));
    EXPECT_EQ(e.where().block, "sub");
    EXPECT_EQ(e.where().parameter, "on_enable");
    EXPECT_NE(e.message().find("no \"enable\": true"), std::string::npos) << e.what();
  }
  {
    const Error e = refused(enabled_sub_with(R"("enable": true, "on_enable": "rest", )", plain));
    EXPECT_EQ(e.where().parameter, "on_enable");
    EXPECT_NE(std::string(e.what()).find("did you mean 'reset'?"), std::string::npos) << e.what();
  }
  {
    const Error e = refused(enabled_sub_with(R"("enable": "yes", )", plain));
    EXPECT_EQ(e.where().parameter, "enable");
    EXPECT_NE(e.message().find("expected true or false"), std::string::npos) << e.what();
  }
  {
    const Error e = refused(enabled_sub_with(R"("enable": true, )", R"({"from": "c", "to": "sub.u"})"));
    EXPECT_EQ(e.where().port, "enable");
    EXPECT_NE(e.message().find("not connected"), std::string::npos) << e.what();
  }
  {  // without enable: true there is no port 'enable'
    const Error e = refused(enabled_sub_with("", plain));
    EXPECT_NE(e.message().find("unknown input port 'enable'"), std::string::npos) << e.what();
  }
  {  // the enable fed by the subsystem's own output (through a UnitDelay inside: still one block)
    const Error e = refused(enabled_sub_with(R"("enable": true, )",
                                             R"({"from": "c", "to": ["sub.u", "k"]}, {"from": "sub.y", "to": ["sub.enable", "log"]})"));
    EXPECT_NE(e.message().find("algebraic loop: the enable port of 'sub' is fed by 'sub/y'"), std::string::npos)
        << e.what();
  }
  {  // sub.y (a UnitDelay inside) -> k -> sub.u (a Gain inside): no loop block by block, but the
     // enabled subsystem runs as one block
    const Error e = refused(enabled_sub_with(
        R"("enable": true, )", R"({"from": "c", "to": "sub.enable"}, {"from": "sub.y", "to": "k"}, {"from": "k", "to": "sub.u"},
                                  {"from": "sub.z", "to": "log"})"));
    EXPECT_NE(e.message().find("algebraic loop: "), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("sub (an enabled subsystem, run as one block)"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("k"), std::string::npos) << e.what();
  }
  {  // ... while the same subsystem, not enabled, is no loop
    EXPECT_NO_THROW(compile_text(enabled_sub_with(
        "", R"({"from": "sub.y", "to": "k"}, {"from": "k", "to": "sub.u"}, {"from": "sub.z", "to": "log"})")));
  }
}

// A continuous-rate TransportDelay (tau_d = 2 steps) inside, fed the clock, enabled at t = 2, 3
// and from 6 on: its clock counts only the steps it ran (as the discrete form counts hits). Held,
// its records 2, 3, 6, 7 come out two running steps later, at t = 6, 7, 8, 9; reset at t = 6, it
// starts again empty and gives `initial` until its new records 6, 7 come out at t = 8, 9.
std::string enabled_transport_delay(const std::string& on_enable) {
  return diagram(R"J(
    {"name": "clk", "type": "Clock"},
    {"name": "en", "type": "Fcn", "params": {"expression": "(u1 > 1.5)*(u1 < 3.5) + (u1 > 5.5)"}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true, "on_enable": ")J" + on_enable + R"J(", "diagram": {
      "blocks": [
        {"name": "u", "type": "Inport"},
        {"name": "delay", "type": "TransportDelay", "params": {"delay": 2}},
        {"name": "y", "type": "Outport"}
      ],
      "links": [{"from": "u", "to": "delay"}, {"from": "delay", "to": "y"}]}}},
    {"name": "ylog", "type": "ToWorkspace"})J",
                 R"({"from": "clk", "to": ["en", "sub.u"]}, {"from": "en", "to": "sub.enable"}, {"from": "sub", "to": "ylog"})",
                 R"({"dt": 1, "t_final": 9, "solver": "ode4"})");
}

TEST(EnabledSubsystem, AContinuousTransportDelayCountsOnlyItsRunningSteps) {
  Simulator held(compile_text(enabled_transport_delay("held")));
  ASSERT_TRUE(held.run().completed);
  EXPECT_EQ(enabled_column(held.log("ylog"), 1), vec({0, 0, 0, 0, 0, 0, 2, 3, 6, 7}));
  Simulator reset(compile_text(enabled_transport_delay("reset")));
  ASSERT_TRUE(reset.run().completed);
  EXPECT_EQ(enabled_column(reset.log("ylog"), 1), vec({0, 0, 0, 0, 0, 0, 0, 0, 6, 7}));
}

}  // namespace
}  // namespace blockrun::testing
