// `blockrun linearize` and `blockrun trim` (docs/diagram-format.md#linearization-and-trim): the
// real program's output files, exit statuses and refusals.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_support.hpp"

namespace blockrun::test::cli {
namespace {

// x' = u - x^3 from x = 1.5, u a Constant 0.
const char* const kCubic = R"({"blockrun": 1, "name": "cubic", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode45"},
 "blocks": [{"name": "u", "type": "Constant", "params": {"value": 0}},
  {"name": "cube", "type": "Product", "params": {"ops": "***"}},
  {"name": "dx", "type": "Sum", "params": {"signs": "+-"}},
  {"name": "x", "type": "Integrator", "params": {"initial": 1.5}}],
 "links": [{"from": "u", "to": "dx.in1"}, {"from": "cube", "to": "dx.in2"}, {"from": "dx", "to": "x"},
  {"from": "x", "to": ["cube.in1", "cube.in2", "cube.in3"]}]})";

struct ControlCommands : ::testing::Test {
  TempDir dir;
  void SetUp() override { std::ofstream(dir.path() / "cubic.json") << kCubic; }
  Outcome blockrun(const std::string& args) { return run_blockrun_in(dir.path(), args, dir.path()); }
  nlohmann::json json(const std::string& name) { return nlohmann::json::parse(read_text(dir.path() / name)); }
};

TEST_F(ControlCommands, TrimWritesTheOperatingPoint) {
  const Outcome o = blockrun("trim cubic.json --free u --fix x=1.5 --out op.json");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("largest |x'|: 0, largest target error: 0"), std::string::npos) << o.out;
  const auto op = json("op.json");
  EXPECT_EQ(op["blockrun_op"], 1);
  EXPECT_EQ(op["states"]["x"][0].get<double>(), 1.5);
  EXPECT_NEAR(op["inputs"]["u.out"][0].get<double>(), 3.375, 1e-10);
}

TEST_F(ControlCommands, LinearizeWritesTheMatricesAsJson) {
  const Outcome o = blockrun("linearize cubic.json --input u --output x cube --out lin.json");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto lin = json("lin.json");
  EXPECT_NEAR(lin["A"][0][0].get<double>(), -6.75, 1e-9);  // -3 x^2 at x = 1.5
  EXPECT_NEAR(lin["B"][0][0].get<double>(), 1, 1e-10);  // rounding: eps |x'| / h with x' = -3.375
  EXPECT_NEAR(lin["C"][1][0].get<double>(), 6.75, 1e-9);
  EXPECT_EQ(lin["sample_time"], 0);
  EXPECT_EQ(lin["states"], nlohmann::json::array({"x[1]"}));
  EXPECT_EQ(lin["outputs"], nlohmann::json::array({"x.out[1]", "cube.out[1]"}));
}

TEST_F(ControlCommands, Refusals) {
  Outcome o = blockrun("linearize cubic.json --input cub --output x");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--input: no block 'cub' with an output in the diagram (did you mean 'cube'?)"), std::string::npos) << o.err;
  o = blockrun("trim cubic.json --target x=1 --fix x=1.5");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("more equations (2: 1 x' = 0 and 1 targets) than unknowns (0:"), std::string::npos) << o.err;
  o = blockrun("trim cubic.json --out op.txt");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--out 'op.txt': a .json file"), std::string::npos) << o.err;
  o = blockrun("linearize cubic.json --help");
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("--input BLOCK[.PORT]"), std::string::npos);
}

}  // namespace
}  // namespace blockrun::test::cli
