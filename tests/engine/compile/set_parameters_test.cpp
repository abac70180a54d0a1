// Re-setting a compiled program's parameters (Program::set_parameters, Simulator::set_parameters):
// the next run is that of a fresh compile with the same values, bit for bit; values that change a
// size, or a sample time, are refused with the block named and the program left as it was.
#include <algorithm>
#include <cstring>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// Constant $v -> Gain $K -> Integrator -> ToWorkspace; the integral through a UnitDelay sampled
// every $T; a RandomNumber (the run's seed) logged.
const std::string kDiagram = diagram(
    R"({"name": "c", "type": "Constant", "params": {"value": "$v"}},
       {"name": "g", "type": "Gain", "params": {"gain": "$K"}},
       {"name": "x", "type": "Integrator", "params": {"initial": [0.5, 0]}},
       {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0]}, "sample_time": "$T"},
       {"name": "n", "type": "RandomNumber"},
       {"name": "log", "type": "ToWorkspace"},
       {"name": "dlog", "type": "ToWorkspace"},
       {"name": "nlog", "type": "ToWorkspace"})",
    R"({"from": "c", "to": "g"}, {"from": "g", "to": "x"}, {"from": "x", "to": ["log", "d"]}, {"from": "d", "to": "dlog"},
       {"from": "n", "to": "nlog"})",
    R"({"dt": 0.01, "t_final": 1, "solver": "ode4"})", R"("parameters": {"K": 2, "v": [1, 2], "T": 0.05})");

CompileOptions with(std::vector<std::pair<std::string, Json>> overrides, std::optional<std::uint64_t> seed = {},
                    std::optional<double> t_final = {}) {
  CompileOptions o;
  o.overrides = std::move(overrides);
  o.seed = seed;
  o.t_final = t_final;
  return o;
}

// Every log of a run, as matrices.
std::vector<Eigen::MatrixXd> logs_of(Simulator& sim) {
  EXPECT_TRUE(sim.run().completed);
  return {sim.log("log"), sim.log("dlog"), sim.log("nlog")};
}

void expect_bit_identical(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(a[i].rows(), b[i].rows());
    ASSERT_EQ(a[i].cols(), b[i].cols());
    EXPECT_EQ(std::memcmp(a[i].data(), b[i].data(), sizeof(double) * static_cast<std::size_t>(a[i].size())), 0);
  }
}

std::vector<Eigen::MatrixXd> fresh_run(const Diagram& model, const CompileOptions& options) {
  Simulator sim(compile(model, test_registry(), options));
  return logs_of(sim);
}

TEST(SetParameters, ARunAfterReSettingEqualsAFreshCompilesRunBitForBit) {
  const auto model = load_diagram_text(kDiagram, "test.json", test_registry());
  Simulator sim(compile(*model, test_registry()));
  const auto first = logs_of(sim);
  const CompileOptions changed = with({{"K", 5}, {"v", Json::array({3, -1.5})}, {"T", 0.05}}, 7, 0.7);
  sim.set_parameters(*model, test_registry(), changed);
  const auto again = logs_of(sim);
  expect_bit_identical(again, fresh_run(*model, changed));
  EXPECT_EQ(again[0].rows(), 71);  // t_final 0.7
  EXPECT_NEAR(again[0](70, 1), 0.5 + 5 * 3 * 0.7, 1e-12);  // x = x0 + K v t
  EXPECT_NEAR(again[0](70, 2), -5 * 1.5 * 0.7, 1e-12);
  EXPECT_NE(again[2](0, 1), first[2](0, 1));  // the seed 7, not 0
  // Back to the diagram's own values: the first run again.
  sim.set_parameters(*model, test_registry(), {});
  expect_bit_identical(logs_of(sim), first);
}

TEST(SetParameters, OnlyTheBlocksWhoseValuesChangedAreMadeAgain) {
  const auto model = load_diagram_text(kDiagram, "test.json", test_registry());
  Program program = compile(*model, test_registry());
  const Block* delay = program.blocks()[index_of(program, "d")].block.get();
  std::vector<std::string> replaced;
  for (int p : program.set_parameters(*model, test_registry(), with({{"K", 3}}))) replaced.push_back(program.blocks()[p].path);
  EXPECT_EQ(replaced, std::vector<std::string>{"g"});
  EXPECT_EQ(program.blocks()[index_of(program, "d")].block.get(), delay);
  EXPECT_EQ(program.blocks()[index_of(program, "g")].block->params().number("gain"), 3);
  EXPECT_TRUE(program.set_parameters(*model, test_registry(), with({{"K", 3}})).empty());  // nothing changed
}

// $K reaches its blocks directly, through another parameter (G = "2*$K") and through the values
// a subsystem passes down (k = "$G + 1", used inside as $k and through its own h = "$k*10"); $w
// reaches one block only; the delay's sample time takes $T. Re-setting one of them remakes only
// the blocks that name it, in whichever way, and equals a fresh compile bit for bit.
const std::string kReachDiagram = diagram(
    R"({"name": "c", "type": "Constant", "params": {"value": [1, 2]}},
       {"name": "g", "type": "Gain", "params": {"gain": "$G"}},
       {"name": "w", "type": "Constant", "params": {"value": ["$w", 1]}},
       {"name": "sub", "type": "Subsystem", "params": {"parameters": {"k": "$G + 1"}, "diagram": {
         "parameters": {"k": 0, "h": "$k*10"},
         "blocks": [{"name": "u", "type": "Inport"}, {"name": "a", "type": "Gain", "params": {"gain": "$k"}},
                    {"name": "b", "type": "Gain", "params": {"gain": "$h"}}, {"name": "one", "type": "Gain"},
                    {"name": "y", "type": "Outport"}],
         "links": [{"from": "u", "to": "a"}, {"from": "a", "to": "b"}, {"from": "b", "to": "one"}, {"from": "one", "to": "y"}]}}},
       {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0]}, "sample_time": "$T"},
       {"name": "log", "type": "ToWorkspace"},
       {"name": "dlog", "type": "ToWorkspace"},
       {"name": "nlog", "type": "ToWorkspace"})",
    R"({"from": "c", "to": "g"}, {"from": "g", "to": "sub.u"}, {"from": "sub.y", "to": ["log", "d"]},
       {"from": "d", "to": "dlog"}, {"from": "w", "to": "nlog"})",
    R"({"dt": 0.01, "t_final": 0.2})", R"("parameters": {"K": 2, "G": "2*$K", "w": 3, "T": 0.05})");

std::vector<std::string> replaced_by(Program& program, const Diagram& model, const CompileOptions& options) {
  std::vector<std::string> replaced;
  for (int p : program.set_parameters(model, test_registry(), options)) replaced.push_back(program.blocks()[p].path);
  std::sort(replaced.begin(), replaced.end());
  return replaced;
}

TEST(SetParameters, TheBlocksAValueReachesThroughParametersAndSubsystemsAreMadeAgain) {
  const auto model = load_diagram_text(kReachDiagram, "test.json", test_registry());
  Program program = compile(*model, test_registry(), with({{"w", 4}}));
  EXPECT_EQ(replaced_by(program, *model, with({{"w", 4}, {"K", 5}})), (std::vector<std::string>{"g", "sub/a", "sub/b"}));
  EXPECT_EQ(replaced_by(program, *model, with({{"K", 5}})), std::vector<std::string>{"w"});  // w back to its own 3
  EXPECT_TRUE(replaced_by(program, *model, with({{"K", 5}, {"w", 3}})).empty());  // the same values, written apart
  EXPECT_EQ(replaced_by(program, *model, with({{"K", 5}, {"w", -0.0}})), std::vector<std::string>{"w"});  // -0 is not 3
  EXPECT_EQ(replaced_by(program, *model, with({{"K", 5}, {"w", 0.0}})), std::vector<std::string>{"w"});  // nor is 0 -0
  const Error e = expect_error([&] { program.set_parameters(*model, test_registry(), with({{"K", 5}, {"T", 0.1}})); });
  EXPECT_EQ(e.where().block, "d");

  Simulator sim(compile(*model, test_registry()));
  for (const CompileOptions& options : {with({{"K", 7}}), with({{"K", 7}, {"w", -2}}), with({{"G", 1}}), with({})}) {
    sim.set_parameters(*model, test_registry(), options);
    expect_bit_identical(logs_of(sim), fresh_run(*model, options));
  }
}

TEST(SetParameters, AValueThatChangesASizeIsRefusedAndTheProgramKeptAsItWas) {
  const auto model = load_diagram_text(kDiagram, "test.json", test_registry());
  Simulator sim(compile(*model, test_registry()));
  const auto first = logs_of(sim);
  const Error e = expect_error(
      [&] { sim.set_parameters(*model, test_registry(), with({{"K", 9}, {"v", Json::array({1, 2, 3})}}, 4)); });
  EXPECT_EQ(e.message(), "the new parameter values change the size of its output 'out' from 2x1 to 3x1; compile again");
  EXPECT_EQ(e.where().block, "c");
  EXPECT_EQ(e.where().file, "test.json");
  EXPECT_EQ(e.hint(), "a compiled diagram keeps its signals' sizes, ports, states and sample times");
  expect_bit_identical(logs_of(sim), first);  // K, the seed: not set either
}

TEST(SetParameters, AValueThatChangesASampleTimeIsRefused) {
  const auto model = load_diagram_text(kDiagram, "test.json", test_registry());
  Program program = compile(*model, test_registry());
  const Error e = expect_error([&] { program.set_parameters(*model, test_registry(), with({{"T", 0.1}})); });
  EXPECT_EQ(e.message(),
            "the new parameter values change its sample time from every 5 steps (from step 0) to every 10 steps (from step 0); "
            "compile again");
  EXPECT_EQ(e.where().block, "d");
}

TEST(SetParameters, ValuesTheDiagramRefusesAreRefusedAsCompileRefusesThem) {
  const auto model = load_diagram_text(kDiagram, "test.json", test_registry());
  Program program = compile(*model, test_registry());
  const Error unknown = expect_error([&] { program.set_parameters(*model, test_registry(), with({{"Kp", 3}})); });
  EXPECT_EQ(unknown.message(), "--set names an unknown parameter 'Kp'");
  const Error early = expect_error([&] { program.set_parameters(*model, test_registry(), with({}, {}, -1.0)); });
  EXPECT_EQ(early.message(), "t_final (-1) is before t_start (0)");
}

}  // namespace
}  // namespace blockrun::testing
