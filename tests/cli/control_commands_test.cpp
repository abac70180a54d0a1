// `blockrun linearize` and `blockrun trim` (docs/diagram-format.md#linearization-and-trim): the
// real program's output files, exit statuses and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_support.hpp"

namespace blockrun::test::cli {
namespace {

// x' = u - x^3 from x = 1.5, u a Constant 0, x logged.
const char* const kCubic = R"({"blockrun": 1, "name": "cubic", "simulation": {"dt": 0.1, "t_final": 1, "solver": "ode45"},
 "blocks": [{"name": "u", "type": "Constant", "params": {"value": 0}},
  {"name": "cube", "type": "Product", "params": {"ops": "***"}},
  {"name": "dx", "type": "Sum", "params": {"signs": "+-"}},
  {"name": "x", "type": "Integrator", "params": {"initial": 1.5}},
  {"name": "log", "type": "ToWorkspace"}],
 "links": [{"from": "u", "to": "dx.in1"}, {"from": "cube", "to": "dx.in2"}, {"from": "dx", "to": "x"},
  {"from": "x", "to": ["cube.in1", "cube.in2", "cube.in3", "log"]}]})";

struct ControlCommands : ::testing::Test {
  TempDir dir;
  void SetUp() override { std::ofstream(dir.path() / "cubic.json") << kCubic; }
  Outcome blockrun(const std::string& args) { return run_blockrun_in(dir.path(), args, dir.path()); }
  nlohmann::json json(const std::string& name) { return nlohmann::json::parse(read_text(dir.path() / name)); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir.path() / name) << text; }
};

// The second column of a log's CSV, below its header.
std::vector<double> logged(const std::string& csv) {
  std::vector<double> values;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) values.push_back(std::stod(line.substr(line.find(',') + 1)));
  return values;
}

// docs/diagram-format.md#operating-points: the trimmed point is an equilibrium of the run that
// starts there, its input held at 3.375 throughout, and the linearization about it.
TEST_F(ControlCommands, ATrimmedOperatingPointHoldsInARunAndIsLinearizedAbout) {
  ASSERT_EQ(blockrun("trim cubic.json --free u --fix x=1.5 --out op.json").status, 0);
  const Outcome run = blockrun("cubic.json --op op.json --out held --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::vector<double> x = logged(read_text(dir.path() / "held/log.csv"));
  ASSERT_EQ(x.size(), 11u);
  double worst = 0;
  for (const double v : x) worst = std::max(worst, std::abs(v - 1.5));
  EXPECT_LE(worst, 1e-10);
  // Without the input the cubic decays from 1.5: the held input is what keeps it there.
  ASSERT_EQ(blockrun("cubic.json --out free --quiet").status, 0);
  EXPECT_LT(logged(read_text(dir.path() / "free/log.csv")).back(), 1.0);
  // u is both an input point and the file's input: one point, at 3.375.
  Outcome o = blockrun("linearize cubic.json --op op.json --input u --output x --out lin.json");
  ASSERT_EQ(o.status, 0) << o.err;
  auto lin = json("lin.json");
  EXPECT_NEAR(lin["A"][0][0].get<double>(), -6.75, 1e-9);  // -3 x^2 at x = 1.5
  EXPECT_NEAR(lin["B"][0][0].get<double>(), 1, 1e-9);
  EXPECT_EQ(lin["inputs"], nlohmann::json::array({"u.out[1]"}));
  // Held, with the input point elsewhere.
  o = blockrun("linearize cubic.json --op op.json --input dx --output cube --out lin2.json");
  ASSERT_EQ(o.status, 0) << o.err;
  lin = json("lin2.json");
  EXPECT_NEAR(lin["A"][0][0].get<double>(), -6.75, 1e-9);
  EXPECT_NEAR(lin["C"][0][0].get<double>(), 6.75, 1e-9);  // d(x^3)/dx
  // A trim from it finds the same point and writes the held input back.
  o = blockrun("trim cubic.json --op op.json --out op2.json");
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  const auto op2 = json("op2.json");
  EXPECT_NEAR(op2["states"]["x"][0].get<double>(), 1.5, 1e-10);
  EXPECT_NEAR(op2["inputs"]["u.out"][0].get<double>(), 3.375, 1e-10);
}

TEST_F(ControlCommands, AnOperatingPointsBadInputsAreRefusedInTheFile) {
  write("unknown.json", R"({"blockrun_op": 1, "t": 0, "states": {"x": [1.5]},
  "inputs": {"uu.out": [3.375]}})");
  Outcome o = blockrun("cubic.json --op unknown.json --quiet");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("unknown.json:2:22: no block 'uu' with an output in the diagram (did you mean 'u'?)"), std::string::npos)
      << o.err;
  o = blockrun("linearize cubic.json --op unknown.json --input u --output x");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("unknown.json:2:22: no block 'uu' with an output"), std::string::npos) << o.err;
  write("size.json", R"({"blockrun_op": 1, "t": 0, "states": {"x": [1.5]}, "inputs": {"u.out": [3.375, 1]}})");
  o = blockrun("cubic.json --op size.json --quiet");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("size.json:1:70: the input 'u.out' has 2 values, but the signal has 1 element"), std::string::npos) << o.err;
  o = blockrun("trim cubic.json --op size.json");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("the input 'u.out' has 2 values, but the signal has 1 element"), std::string::npos) << o.err;
  write("port.json", R"({"blockrun_op": 1, "t": 0, "states": {}, "inputs": {"u.ot": [1]}})");
  o = blockrun("cubic.json --op port.json --quiet");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("'u' (Constant) has no output 'ot' (did you mean 'out'?)"), std::string::npos) << o.err;
  o = blockrun("linearize cubic.json --op size.json --at 0.5 --input u --output x");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--at and --op both give the operating point"), std::string::npos) << o.err;
}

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
