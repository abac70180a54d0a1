// Algebraic loops at compile time (docs/diagram-format.md#algebraic-loops): refused by default
// with a hint that names "solve"; with simulation.algebraic_loops "solve" each loop is cut at its
// first block's inputs from the loop, and a LoopCut block stands before its blocks in the order.
#include "engine/compile/loops.hpp"

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// y = 3 (u - y): e = u - y (Sum), y = 3 e (Gain), listed u, e, y, log.
std::string three_u_minus_y(const std::string& setting) {
  return diagram(R"({"name": "u", "type": "Constant", "params": {"value": 2}},
                    {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
                    {"name": "y", "type": "Gain", "params": {"gain": 3}},
                    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "u", "to": "e.in1"}, {"from": "e", "to": "y"}, {"from": "y", "to": ["e.in2", "log"]})",
                 R"({"dt": 0.1, "t_final": 0.2)" + setting + "}");
}

TEST(AlgebraicLoops, RefusedByDefaultWithAHintThatNamesSolve) {
  for (const std::string setting : {std::string(), std::string(R"(, "algebraic_loops": "error")")}) {
    const Error e = expect_error([&] { compile_text(three_u_minus_y(setting)); });
    EXPECT_NE(e.message().find("algebraic loop: y -> e -> y"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find(R"("algebraic_loops": "solve")"), std::string::npos) << e.hint();
  }
}

TEST(AlgebraicLoops, AnUnknownValueIsRefusedWithTheNearName) {
  const Error e = expect_error([] { compile_text(three_u_minus_y(R"(, "algebraic_loops": "solv")")); });
  EXPECT_NE(e.message().find(R"(simulation.algebraic_loops must be "error" or "solve", found "solv")"), std::string::npos)
      << e.what();
  EXPECT_EQ(e.hint(), "did you mean 'solve'?");
  EXPECT_EQ(e.where().line, 1);
  const Error not_text = expect_error([] { compile_text(three_u_minus_y(R"(, "algebraic_loops": true)")); });
  EXPECT_NE(not_text.message().find("found true"), std::string::npos) << not_text.what();
}

TEST(AlgebraicLoops, SolvedLoopIsCutAtItsFirstBlocksInputAndTheNoteSaysSo) {
  const Program p = compile_text(three_u_minus_y(R"(, "algebraic_loops": "solve")"));
  EXPECT_EQ(order_of(p), (std::vector<std::string>{"u", "algebraic loop e -> y -> e", "e", "y", "log"}));
  ASSERT_EQ(p.notes().size(), 1u);
  EXPECT_EQ(p.notes()[0], "algebraic loop e -> y -> e solved at e.in2 (Newton)");
  const ProgramBlock& cut = p.blocks()[1];
  EXPECT_EQ(cut.type, "AlgebraicLoop");
  EXPECT_FALSE(cut.solved_in_loop);
  EXPECT_TRUE(p.blocks()[2].solved_in_loop);
  EXPECT_TRUE(p.blocks()[3].solved_in_loop);
  EXPECT_FALSE(p.blocks()[4].solved_in_loop);
  // e.in2 reads the guess (the LoopCut's output), which is fed by y.
  EXPECT_EQ(p.blocks()[2].sources[1], (std::pair<int, int>{1, 0}));
  ASSERT_EQ(cut.sources.size(), 1u);
  EXPECT_EQ(cut.sources[0], (std::pair<int, int>{3, 0}));
  EXPECT_EQ(p.blocks()[4].sources[0], (std::pair<int, int>{3, 0}));
  const auto lines = p.execution_order();
  EXPECT_EQ(lines[1], "2. algebraic loop e -> y -> e (AlgebraicLoop), v1 1x1: in1 <- y.out") << lines[1];
  EXPECT_EQ(lines[2], "3. e (Sum), out 1x1: in1 <- u.out, in2 <- algebraic loop e -> y -> e.v1") << lines[2];
}

TEST(AlgebraicLoops, ABlockFeedingItselfIsALoopOfOne) {
  const Program p = compile_text(diagram(R"J({"name": "f", "type": "Fcn", "params": {"expression": "cos(u1)"}})J",
                                         R"({"from": "f", "to": "f"})", R"({"dt": 0.1, "t_final": 0, "algebraic_loops": "solve"})"));
  ASSERT_EQ(p.notes().size(), 1u);
  EXPECT_EQ(p.notes()[0], "algebraic loop f -> f solved at f.in (Newton)");
}

TEST(AlgebraicLoops, ALoopWithTwoCyclesIsCutWhereverItStalls) {
  // a -> b -> a and b -> c -> b: cutting a's input leaves b -> c -> b, so c... b is next in listing.
  const Program p = compile_text(diagram(
      R"({"name": "a", "type": "Gain", "params": {"gain": 0.5}},
         {"name": "b", "type": "Sum", "params": {"signs": "++"}},
         {"name": "c", "type": "Gain", "params": {"gain": 0.25}})",
      R"({"from": "b", "to": ["a", "c"]}, {"from": "a", "to": "b.in1"}, {"from": "c", "to": "b.in2"})",
      R"({"dt": 0.1, "t_final": 0, "algebraic_loops": "solve"})"));
  ASSERT_EQ(p.notes().size(), 1u);
  EXPECT_EQ(p.notes()[0], "algebraic loop a -> b -> c -> a solved at a.in, b.in2 (Newton)");
}

TEST(AlgebraicLoops, ALoopThroughAnEnabledSubsystemTakenWholeStaysRefused) {
  // The subsystem's output feeds a Sum that feeds its input: the subsystem runs as one block.
  const std::string text = diagram(R"J(
    {"name": "on", "type": "Constant", "params": {"value": 1}},
    {"name": "s", "type": "Sum", "params": {"signs": "++"}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true, "diagram": {
      "blocks": [{"name": "u", "type": "Inport"}, {"name": "g", "type": "Gain", "params": {"gain": 0.5}},
                 {"name": "y", "type": "Outport"}],
      "links": [{"from": "u", "to": "g"}, {"from": "g", "to": "y"}]}}})J",
                                   R"({"from": "on", "to": ["s.in1", "sub.enable"]}, {"from": "s", "to": "sub.u"},
                                      {"from": "sub.y", "to": "s.in2"})",
                                   R"({"dt": 0.1, "t_final": 1, "algebraic_loops": "solve"})");
  const Error e = expect_error([&] { compile_text(text); });
  EXPECT_NE(e.message().find("algebraic loop through 'sub', an enabled or triggered subsystem run as one block"),
            std::string::npos) << e.what();
}

TEST(StronglyConnectedComponents, FindsEachCycleAndLoneVertices) {
  // 0 -> 1 -> 2 -> 0, 2 -> 3, 3 -> 4 -> 3, 5 alone.
  const auto components = strongly_connected_components({{1}, {2}, {0, 3}, {4}, {3}, {}});
  std::vector<std::vector<int>> sorted = components;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::vector<int>>{{0, 1, 2}, {3, 4}, {5}}));
}

}  // namespace
}  // namespace blockrun::testing
