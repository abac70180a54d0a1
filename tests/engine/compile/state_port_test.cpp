// State outputs (Block::add_state_output, docs/diagram-format.md#events): the engine's StatePort
// before its block, links from the state output redirected to it, so a loop from a state back
// into its own block through feedthrough inputs is no algebraic loop.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// An Integrator `v` with its state port fed back, through a Gain, into its own x0; `from` says
// which of its outputs feeds the Gain.
std::string loop_through(const std::string& from) {
  return diagram(R"({"name": "g", "type": "Constant", "params": {"value": -9.81}},
                    {"name": "k", "type": "Gain", "params": {"gain": -0.8}},
                    {"name": "v", "type": "Integrator",
                     "params": {"reset": "falling", "initial_source": "external", "state_port": true}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "g", "to": ["v.in", "v.reset"]}, {"from": ")" + from + R"(", "to": "k"},
                    {"from": "k", "to": "v.x0"}, {"from": "v.out", "to": "log"})",
                 R"({"dt": 0.1, "t_final": 1, "solver": "ode4"})");
}

TEST(StatePort, IsABlockOfItsOwnBeforeItsOwnerAndBreaksTheLoop) {
  const Program p = compile_text(loop_through("v.state"));
  const std::vector<std::string> order = order_of(p);
  ASSERT_LT(index_of(p, "v (state port)"), order.size());
  EXPECT_LT(index_of(p, "v (state port)"), index_of(p, "k"));
  EXPECT_LT(index_of(p, "k"), index_of(p, "v"));
  const ProgramBlock& proxy = p.blocks()[index_of(p, "v (state port)")];
  EXPECT_EQ(proxy.type, "Integrator");
  ASSERT_EQ(proxy.block->input_count(), 1);
  EXPECT_FALSE(proxy.block->input_port(0).feedthrough);
  EXPECT_EQ(p.blocks()[proxy.sources[0].first].path, "v");
  // The Gain reads the StatePort, not the Integrator's own state buffer.
  const ProgramBlock& gain = p.blocks()[index_of(p, "k")];
  EXPECT_EQ(p.blocks()[gain.sources[0].first].path, "v (state port)");
  bool listed = false;
  for (const std::string& line : p.execution_order())
    if (line.find("v (state port) (Integrator)") != std::string::npos) {
      EXPECT_NE(line.find("state <- v.state (not feedthrough)"), std::string::npos) << line;
      listed = true;
    }
  EXPECT_TRUE(listed);
}

TEST(StatePort, TheOutputInsteadIsAnAlgebraicLoop) {
  const Error e = expect_error([] { compile_text(loop_through("v.out")); });
  EXPECT_NE(e.message().find("algebraic loop"), std::string::npos) << e.what();
}

// At a reset the state port shows the state before it (ode4: the reset tested at grid times).
TEST(StatePort, ShowsTheStateBeforeTheResetAtTheSameInstant) {
  const std::string json = diagram(R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                    {"name": "s", "type": "Step", "params": {"time": 0.25, "before": 1, "after": -1}},
                    {"name": "k", "type": "Gain", "params": {"gain": -0.5}},
                    {"name": "v", "type": "Integrator",
                     "params": {"reset": "falling", "initial_source": "external", "state_port": true}},
                    {"name": "log_out", "type": "ToWorkspace"}, {"name": "log_state", "type": "ToWorkspace"})",
                 R"({"from": "one", "to": "v.in"}, {"from": "s", "to": "v.reset"}, {"from": "v.state", "to": ["k", "log_state"]},
                    {"from": "k", "to": "v.x0"}, {"from": "v.out", "to": "log_out"})",
                 R"({"dt": 0.1, "t_final": 0.5, "solver": "ode4"})");
  auto model = load_diagram_text(json, "t.json", test_registry());
  Simulator sim(compile(*model, test_registry(), {}));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed);
  const Eigen::MatrixXd out = sim.logs().get("log_out").matrix(), state = sim.logs().get("log_state").matrix();
  // x(0) = x0 = -0.5 * 0 = 0, x' = 1; at t = 0.3 (the first grid time after the Step's fall) the
  // state is 0.3, the reset sets x := -0.5 * 0.3 = -0.15; then x' = 1 again.
  EXPECT_NEAR(out(2, 1), 0.2, 1e-12);
  EXPECT_NEAR(state(3, 1), 0.3, 1e-12);
  EXPECT_NEAR(out(3, 1), -0.15, 1e-12);
  EXPECT_NEAR(state(4, 1), -0.05, 1e-12);
  EXPECT_NEAR(out(5, 1), 0.05, 1e-12);
}

// A block of the test's own with a state output, to show that the engine knows no block type:
// discrete state x_(k+1) = u_k from x_0 = 1, out = x + u (direct feedthrough), state = x.
class StateEcho final : public Block {
 public:
  static BlockInfo info() { return BlockInfo("StateEcho", "test", "x' = u; out = x + u; state = x"); }
  explicit StateEcho(const Params& params) : Block(params) {
    add_input("in");
    add_output("out");
    add_state_output("state");
    declare_state();
  }
  void infer_sizes(SizeContext& sizes) override {
    sizes.set_output(0, Size{1, 1});
    sizes.set_output(1, Size{1, 1});
  }
  void initialize() override { x_ = 1; }
  void output(const Step&) override { out(0)(0) = x_ + in(0)(0); }
  void update(const Step&) override { x_ = in(0)(0); }
  void state_output(int, Signal value) override { value(0) = x_; }

 private:
  double x_ = 1;
};

TEST(StatePort, AnyBlockTypeMayDeclareOne) {
  Registry registry = standard_registry();
  registry.add<StateEcho>();
  const auto loop = [&](const std::string& from) {
    return diagram(R"({"name": "e", "type": "StateEcho"}, {"name": "k", "type": "Gain", "params": {"gain": 0.5}},
                      {"name": "log_out", "type": "ToWorkspace"}, {"name": "log_state", "type": "ToWorkspace"})",
                   R"({"from": ")" + from + R"(", "to": "k"}, {"from": "k", "to": "e.in"}, {"from": "e.out", "to": "log_out"},
                      {"from": "e.state", "to": "log_state"})",
                   R"({"dt": 1, "t_final": 3})");
  };
  const Error e = expect_error([&] { compile_text(loop("e.out"), {}, "test.json", registry); });
  EXPECT_NE(e.message().find("algebraic loop"), std::string::npos) << e.what();
  Simulator sim(compile_text(loop("e.state"), {}, "test.json", registry));
  ASSERT_TRUE(sim.run().completed);
  // x = 1, 0.5, 0.25, 0.125 (x_(k+1) = u_k = 0.5 x_k), out = x + u = 1.5 x.
  const Eigen::MatrixXd state = sim.log("log_state"), out = sim.log("log_out");
  for (Eigen::Index k = 0; k < 4; ++k) {
    EXPECT_EQ(state(k, 1), std::pow(0.5, static_cast<double>(k))) << k;
    EXPECT_EQ(out(k, 1), 1.5 * std::pow(0.5, static_cast<double>(k))) << k;
  }
}

}  // namespace
}  // namespace blockrun::testing
