// Execution order (docs/diagram-format.md#3-time-and-execution-order): sorted by direct feedthrough, not by listing order; a forward-Euler
// integrator breaks a loop, a backward-Euler one (direct feedthrough) makes it algebraic.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

TEST(ExecutionOrder, FollowsDataFlowNotListing) {
  // Listed sink first, source last: the data flows c -> g1 -> g2 -> log.
  const Program p = compile_text(diagram(
      R"({"name": "log", "type": "ToWorkspace"},
         {"name": "g2", "type": "Gain", "params": {"gain": 3}},
         {"name": "g1", "type": "Gain", "params": {"gain": 2}},
         {"name": "c", "type": "Constant", "params": {"value": 1}})",
      R"({"from": "g2", "to": "log"}, {"from": "g1", "to": "g2"}, {"from": "c", "to": "g1"})"));
  EXPECT_EQ(order_of(p), (std::vector<std::string>{"c", "g1", "g2", "log"}));
  // Program::execution_order() lists the same order, numbered, with each input's source.
  const auto lines = p.execution_order();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("1. c (Constant)", 0), 0u) << lines[0];
  EXPECT_NE(lines[2].find("3. g2 (Gain)"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("in <- g1.out"), std::string::npos) << lines[2];
  EXPECT_EQ(lines[3].rfind("4. log (ToWorkspace)", 0), 0u) << lines[3];

  // Running it gives the value through the chain at step 0 already (the order is right).
  Simulator sim(compile_text(diagram(
      R"({"name": "log", "type": "ToWorkspace"},
         {"name": "g2", "type": "Gain", "params": {"gain": 3}},
         {"name": "g1", "type": "Gain", "params": {"gain": 2}},
         {"name": "c", "type": "Constant", "params": {"value": 1}})",
      R"({"from": "g2", "to": "log"}, {"from": "g1", "to": "g2"}, {"from": "c", "to": "g1"})")));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  EXPECT_DOUBLE_EQ(m(0, 1), 6.0);
}

TEST(ExecutionOrder, NonFeedthroughBlockRunsBeforeItsSource) {
  // A UnitDelay's input is not direct feedthrough: the delay may run before the Gain feeding it.
  // Listing: g (fed by d), d (fed by g): a loop broken by d, so d must come first.
  const Program p = compile_text(diagram(
      R"({"name": "g", "type": "Gain", "params": {"gain": 2}},
         {"name": "s", "type": "Sum", "params": {"signs": "++"}},
         {"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "d", "type": "UnitDelay", "params": {"initial": 0}})",
      R"({"from": "d", "to": "s.in1"}, {"from": "one", "to": "s.in2"}, {"from": "s", "to": "g"},
         {"from": "g", "to": "d"})"));
  EXPECT_LT(index_of(p, "d"), index_of(p, "s"));
  EXPECT_LT(index_of(p, "one"), index_of(p, "s"));
  EXPECT_LT(index_of(p, "s"), index_of(p, "g"));
}

std::string integrator_loop(const std::string& method) {
  // e = r - y; y = integral(e): a first-order lag.
  return diagram(R"({"name": "r", "type": "Constant", "params": {"value": 1}},
                    {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
                    {"name": "y", "type": "DiscreteIntegrator", "params": {"method": ")" + method + R"("}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "r", "to": "e.in1"}, {"from": "y", "to": ["e.in2", "log"]}, {"from": "e", "to": "y"})",
                 R"({"dt": 0.1, "t_final": 0.5})");
}

TEST(Feedthrough, ForwardEulerIntegratorBreaksALoop) {
  Program p = compile_text(integrator_loop("forward_euler"));
  // The integrator's input is not feedthrough: it runs first, before the Sum that feeds it.
  EXPECT_LT(index_of(p, "y"), index_of(p, "e"));
  EXPECT_FALSE(p.find("y")->block->input_port(0).feedthrough);
  Simulator sim(std::move(p));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 6);
  // y_{k+1} = y_k + 0.1*(1 - y_k), y_0 = 0: y_k = 1 - 0.9^k
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(m(k, 1), 1 - std::pow(0.9, k), 1e-15) << "k = " << k;
}

TEST(Feedthrough, BackwardEulerIntegratorIsFeedthroughAndMakesAnAlgebraicLoop) {
  const Error e = expect_error([] { compile_text(integrator_loop("backward_euler")); });
  const std::string what = e.what();
  EXPECT_NE(what.find("algebraic loop"), std::string::npos) << what;
  // The loop's blocks, in order, back to the first.
  const bool ey = what.find("e -> y -> e") != std::string::npos;
  const bool ye = what.find("y -> e -> y") != std::string::npos;
  EXPECT_TRUE(ey || ye) << what;
  // Outside a loop, backward Euler is feedthrough: y_0 = x_0 + T*u_0.
  Simulator sim(compile_text(diagram(
      R"({"name": "u", "type": "Constant", "params": {"value": 2}},
         {"name": "y", "type": "DiscreteIntegrator", "params": {"method": "backward_euler", "initial": 1}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "y"}, {"from": "y", "to": "log"})", R"({"dt": 0.1, "t_final": 0.2})")));
  EXPECT_TRUE(sim.program().find("y")->block->input_port(0).feedthrough);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  EXPECT_NEAR(m(0, 1), 1.2, 1e-15);
  EXPECT_NEAR(m(1, 1), 1.4, 1e-15);
  EXPECT_NEAR(m(2, 1), 1.6, 1e-15);
}

TEST(Feedthrough, AlgebraicLoopOfThreeListsBlocksInOrder) {
  // a -> b -> c -> a, all Gains; the message walks the loop along the data flow.
  const Error e = expect_error([] {
    compile_text(diagram(R"({"name": "a", "type": "Gain"}, {"name": "b", "type": "Gain"}, {"name": "c", "type": "Gain"})",
                         R"({"from": "a", "to": "b"}, {"from": "b", "to": "c"}, {"from": "c", "to": "a"})"));
  });
  const std::string what = e.what();
  const bool ok = what.find("a -> b -> c -> a") != std::string::npos || what.find("b -> c -> a -> b") != std::string::npos ||
                  what.find("c -> a -> b -> c") != std::string::npos;
  EXPECT_TRUE(ok) << what;
}

}  // namespace
}  // namespace blockrun::testing
