// The sizes pass (engine/compile/sizes.cpp): sizes driven by the graph, each block asked a bounded
// number of times whatever the listing order, loops cut by blocks with state, and assumptions
// revised when a loop's signal turns out larger.
#include "benchmarks/large_diagrams.hpp"
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A pass-through block that counts how often it is asked for its sizes.
class CountingGain final : public Block {
 public:
  static BlockInfo info() {
    return BlockInfo("CountingGain", "test", "y = u; counts its infer_sizes calls.").input("in", "u").output("out", "u");
  }
  explicit CountingGain(const Params& p) : Block(p) {
    add_input("in");
    add_output("out");
  }
  void infer_sizes(SizeContext& s) override {
    ++asked;
    s.set_output(0, s.input(0));
  }
  void output(const Step&) override { out(0) = in(0); }
  static inline long asked = 0;
};

// Not direct feedthrough, yet without state: no loop can be cut at it.
class Latch final : public Block {
 public:
  static BlockInfo info() { return BlockInfo("Latch", "test", "y = u, read late.").input("in", "u").output("out", "u"); }
  explicit Latch(const Params& p) : Block(p) {
    add_input("in", /*feedthrough=*/false);
    add_output("out");
  }
  void infer_sizes(SizeContext& s) override { s.set_output(0, s.input(0)); }
};

const Registry& counting_registry() {
  static const Registry r = [] {
    Registry reg = standard_registry();
    reg.add<CountingGain>();
    reg.add<Latch>();
    return reg;
  }();
  return r;
}

// n CountingGains in a chain from a 2-vector Constant, listed from the last to the first.
std::string backward_chain(int n) {
  std::string blocks, links;
  for (int i = n - 1; i >= 0; --i) {
    blocks += R"({"name": "g)" + std::to_string(i) + R"(", "type": "CountingGain"}, )";
    links += R"({"from": ")" + (i == 0 ? std::string("src") : "g" + std::to_string(i - 1)) + R"(", "to": "g)" +
             std::to_string(i) + "\"}, ";
  }
  blocks += R"({"name": "src", "type": "Constant", "params": {"value": [1, 2]}}, {"name": "log", "type": "ToWorkspace"})";
  links += R"({"from": "g)" + std::to_string(n - 1) + R"(", "to": "log"})";
  return diagram(blocks, links);
}

TEST(Sizes, EachBlockIsAskedOnceWhateverTheListingOrder) {
  const int n = 3000;
  CountingGain::asked = 0;
  Program p = compile_text(backward_chain(n), {}, "chain.json", counting_registry());
  EXPECT_EQ(CountingGain::asked, n);  // the fixpoint over the listing asked n(n+1)/2 times
  const ProgramBlock* last = p.find("g" + std::to_string(n - 1));
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->block->output_count(), 1);
  Simulator sim(std::move(p));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd log = sim.log("log");
  ASSERT_EQ(log.cols(), 3);  // t and the 2-vector, passed through 3000 blocks
  EXPECT_EQ(log(0, 1), 1.0);
  EXPECT_EQ(log(0, 2), 2.0);
}

// k independent loops s_i = c + d_i, d_i = UnitDelay(s_i) with a scalar initial on a 3-vector c:
// each loop's delay is first assumed scalar, then revised to 3x1.
std::string loops(int k) {
  std::string blocks = R"({"name": "c", "type": "Constant", "params": {"value": [1, 2, 3]}})";
  std::string links;
  for (int i = 0; i < k; ++i) {
    const std::string s = "s" + std::to_string(i), d = "d" + std::to_string(i);
    blocks += R"(, {"name": ")" + d + R"(", "type": "UnitDelay"}, {"name": ")" + s + R"(", "type": "Sum"})";
    links += std::string(i ? ", " : "") + R"({"from": "c", "to": ")" + s + R"(.in1"}, {"from": ")" + d + R"(", "to": ")" +
             s + R"(.in2"}, {"from": ")" + s + R"(", "to": ")" + d + "\"}";
  }
  return diagram(blocks + R"(, {"name": "log", "type": "ToWorkspace"})", links + R"(, {"from": "d0", "to": "log"})",
                 R"({"dt": 1, "t_final": 2})");
}

TEST(Sizes, LoopAssumptionsAreRevisedToTheRealSize) {
  Simulator sim(compile_text(loops(20)));
  for (const auto& b : sim.program().blocks())
    if (b.type != "ToWorkspace") EXPECT_EQ(b.block->output_count(), 1);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd log = sim.log("log");
  ASSERT_EQ(log.rows(), 3);
  ASSERT_EQ(log.cols(), 4);                   // d0 is 3x1
  EXPECT_EQ(log.row(0).tail(3).sum(), 0.0);  // x_0 = 0
  EXPECT_EQ(log(1, 1), 1.0);                 // x_1 = c + x_0
  EXPECT_EQ(log(2, 3), 6.0);                 // x_2 = c + x_1 = 2c
}

TEST(Sizes, AVectorInitialSettlesItsLoopWithoutAnAssumption) {
  Program p = compile_text(diagram(
      R"({"name": "s", "type": "Sum"}, {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0, 0, 0]}},
         {"name": "c", "type": "Constant", "params": {"value": 1}}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "c", "to": "s.in1"}, {"from": "d", "to": ["s.in2", "log"]}, {"from": "s", "to": "d"})"));
  Simulator sim(std::move(p));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(sim.log("log").cols(), 5);  // t and the 4-vector
}

TEST(Sizes, AnUnsettledLoopNamesAtMostTenOfItsBlocks) {
  // A loop cut only by a Latch (not feedthrough, but no state): nothing in it can be assumed.
  std::string blocks = R"({"name": "latch", "type": "Latch"})", links = R"({"from": "latch", "to": "g0"})";
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    blocks += R"(, {"name": "g)" + std::to_string(i) + R"(", "type": "CountingGain"})";
    links += R"(, {"from": "g)" + std::to_string(i) + R"(", "to": ")" + (i + 1 < n ? "g" + std::to_string(i + 1) : "latch") + "\"}";
  }
  const Error e = expect_error([&] { compile_text(diagram(blocks, links), {}, "loop.json", counting_registry()); });
  EXPECT_NE(e.message().find("cannot work out the signal sizes of: latch, g0, g1,"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find(", and 21 more (each waits"), std::string::npos) << e.message();
  EXPECT_EQ(e.where().block, "latch");
}

TEST(Sizes, GeneratedLargeDiagramsCompileAndRun) {
  const Registry registry = standard_registry();
  for (const std::string& text : {bench::chain_diagram(3001), bench::random_diagram(3000)}) {
    auto model = load_diagram_text(text, "large.json", registry);
    Simulator sim(compile(*model, registry));
    EXPECT_GE(sim.program().blocks().size(), 2900u);
    EXPECT_TRUE(sim.run().completed);
  }
}

}  // namespace
}  // namespace blockrun::testing
