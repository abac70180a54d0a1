// Subsystems (docs/diagram-format.md#1-a-diagram-file and #46-structure): inline and by path, parameters passed down and evaluated in the
// parent, lexical scope, robots looked up outwards, loops through subsystems, log names and
// error paths.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A test block with a robot parameter: outputs the number of the robot's joints.
class RobotProbe final : public Block {
 public:
  static BlockInfo info() {
    return BlockInfo("RobotProbe", "test", "Outputs the number of joints of its robot.")
        .param(ParamSpec::definition("robot", "robots", "robot", "the robot"))
        .output("out", "the joint count");
  }
  explicit RobotProbe(const Params& p) : Block(p) {
    const Definition& r = p.definition("robot");
    joints_ = static_cast<double>(r.value.at("joints").size());
    add_output("out");
  }
  void infer_sizes(SizeContext& s) override { s.set_output(0, {1, 1}); }
  void output(const Step&) override { out(0)(0, 0) = joints_; }

 private:
  double joints_ = 0;
};

const Registry& subsystem_probe_registry() {
  static const Registry r = [] {
    Registry reg = standard_registry();
    reg.add<RobotProbe>();
    return reg;
  }();
  return r;
}

const char* const kGainSub = R"({
  "parameters": {"k": 1},
  "blocks": [
    {"name": "u", "type": "Inport"},
    {"name": "g", "type": "Gain", "params": {"gain": "$k"}},
    {"name": "y", "type": "Outport"}
  ],
  "links": [{"from": "u", "to": "g"}, {"from": "g", "to": "y"}]
})";

TEST(Subsystem, InlineWithParameterEvaluatedInParent) {
  Simulator sim(compile_text(diagram(
      std::string(R"({"name": "c", "type": "Constant", "params": {"value": 1.5}},
         {"name": "sub", "type": "Subsystem", "params": {"parameters": {"k": "2*$a"}, "diagram": )") +
          kGainSub + R"(}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "c", "to": "sub"}, {"from": "sub", "to": "log"})", R"({"dt": 0.1, "t_final": 0.1})",
      R"("parameters": {"a": 3})")));
  EXPECT_NE(sim.program().find("sub/g"), nullptr);
  EXPECT_EQ(sim.program().find("sub/u"), nullptr);  // ports are flattened away
  ASSERT_TRUE(sim.run().completed);
  EXPECT_DOUBLE_EQ(sim.log("log")(0, 1), 9.0);  // 1.5 * 2 * 3
}

// An expression naming a parameter that is itself an expression: the inner one is evaluated
// while the outer one is (expressions are evaluated one at a time, and that must not wait on itself).
TEST(Subsystem, AnExpressionOfAParameterThatIsAnExpression) {
  Simulator sim(compile_text(diagram(
      std::string(R"({"name": "c", "type": "Constant", "params": {"value": "$b + 1"}},
         {"name": "sub", "type": "Subsystem", "params": {"parameters": {"k": "$b*2"}, "diagram": )") +
          kGainSub + R"(}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "c", "to": "sub"}, {"from": "sub", "to": "log"})", R"({"dt": 0.1, "t_final": 0.1})",
      R"("parameters": {"a": 3, "b": "2*$a"})")));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_DOUBLE_EQ(sim.log("log")(0, 1), 84.0);  // (6 + 1) * 12
}

TEST(Subsystem, ByPathRelativeToTheDiagramFile) {
  TempDir dir;
  dir.write("parts/gain.json", kGainSub);
  const fs::path top = dir.write("top.json", diagram(
      R"({"name": "c", "type": "Constant", "params": {"value": 2}},
         {"name": "sub", "type": "Subsystem", "params": {"diagram": "parts/gain.json", "parameters": {"k": "$a + 1"}}},
         {"name": "plain", "type": "Subsystem", "params": {"diagram": "parts/gain.json"}},
         {"name": "log", "type": "ToWorkspace"}, {"name": "plog", "type": "ToWorkspace"})",
      R"({"from": "c", "to": ["sub.u", "plain.1"]}, {"from": "sub.y", "to": "log"}, {"from": "plain", "to": "plog"})",
      R"({"dt": 0.1, "t_final": 0.1})", R"("parameters": {"a": 4})"));
  auto model = load_diagram(top.string(), test_registry());
  Simulator sim(compile(*model, test_registry()));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_DOUBLE_EQ(sim.log("log")(0, 1), 10.0);  // 2 * (4 + 1)
  EXPECT_DOUBLE_EQ(sim.log("plog")(0, 1), 2.0);  // the subsystem's own default k = 1
}

TEST(Subsystem, AFolderForItsFileIsRefusedNamingTheBlock) {
  // A folder opened as a file read as the largest size there is: std::bad_alloc.
  TempDir dir;
  dir.write("parts/gain.json", kGainSub);
  const fs::path top = dir.write("top.json", diagram(R"({"name": "sub", "type": "Subsystem", "params": {"diagram": "parts"}})", ""));
  const Error e = expect_error([&] { load_diagram(top.string(), test_registry()); });
  EXPECT_EQ(e.where().block, "sub") << e.what();
  EXPECT_NE(e.message().find("parts' is a folder, not a JSON file"), std::string::npos) << e.what();
}

TEST(Subsystem, InnerBlockCannotSeeParentParameter) {
  const Error e = expect_error([] {
    compile_text(diagram(
        R"({"name": "c", "type": "Constant", "params": {"value": 1}},
           {"name": "sub", "type": "Subsystem", "params": {"diagram": {
              "blocks": [{"name": "u", "type": "Inport"},
                         {"name": "g", "type": "Gain", "params": {"gain": "$a"}},
                         {"name": "y", "type": "Outport"}],
              "links": [{"from": "u", "to": "g"}, {"from": "g", "to": "y"}]}}},
           {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "c", "to": "sub"}, {"from": "sub", "to": "log"})", R"({"dt": 0.1, "t_final": 0.1})",
        R"("parameters": {"a": 3})"));
  });
  const std::string what = e.what();
  EXPECT_NE(what.find("unknown parameter '$a'"), std::string::npos) << what;
  EXPECT_EQ(e.where().block, "sub/g") << what;
  EXPECT_EQ(e.where().parameter, "gain") << what;
}

TEST(Subsystem, PassingAnUndeclaredParameterIsRefused) {
  const Error e = expect_error([] {
    compile_text(diagram(std::string(R"({"name": "c", "type": "Constant", "params": {"value": 1}},
           {"name": "sub", "type": "Subsystem", "params": {"parameters": {"kk": 2}, "diagram": )") +
                             kGainSub + R"(}}, {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "c", "to": "sub"}, {"from": "sub", "to": "log"})"));
  });
  const std::string what = e.what();
  EXPECT_NE(what.find("declares no parameter 'kk'"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean 'k'?"), std::string::npos) << what;
  EXPECT_EQ(e.where().block, "sub");
}

TEST(Subsystem, RobotsAreLookedUpOutwards) {
  // The robot is defined at the top; a block two subsystems down names it.
  const std::string scara = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/scara.json";
  const std::string text = diagram(
      R"({"name": "outer", "type": "Subsystem", "params": {"diagram": {
            "blocks": [{"name": "inner", "type": "Subsystem", "params": {"diagram": {
                          "blocks": [{"name": "p", "type": "RobotProbe", "params": {"robot": "arm"}},
                                     {"name": "y", "type": "Outport"}],
                          "links": [{"from": "p", "to": "y"}]}}},
                       {"name": "y", "type": "Outport"}],
            "links": [{"from": "inner", "to": "y"}]}}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "outer", "to": "log"})", R"({"dt": 0.1, "t_final": 0.1})",
      R"("robots": {"arm": ")" + scara + R"("})");
  auto model = load_diagram_text(text, "robots.json", subsystem_probe_registry());
  Simulator sim(compile(*model, subsystem_probe_registry()));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_DOUBLE_EQ(sim.log("log")(0, 1), 4.0);  // the SCARA's four joints

  // A robot nobody defines is refused at the block that names it, with the near name.
  std::string wrong = text;
  wrong.replace(wrong.find(R"("robot": "arm")"), 14, R"("robot": "arn")");
  const Error e = expect_error([&] {
    auto m = load_diagram_text(wrong, "robots.json", subsystem_probe_registry());
    compile(*m, subsystem_probe_registry());
  });
  const std::string what = e.what();
  EXPECT_NE(what.find("unknown robot 'arn'"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean 'arm'?"), std::string::npos) << what;
  EXPECT_EQ(e.where().block, "outer/inner/p") << what;
}

TEST(Subsystem, LoopBrokenByUnitDelayInsideIsNotAlgebraic) {
  // s = 1 + d(s): the delay sits inside the subsystem. y_k = k (s_k = 1 + s_{k-1}, d_0 = 0).
  Simulator sim(compile_text(diagram(
      R"({"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "s", "type": "Sum"},
         {"name": "sub", "type": "Subsystem", "params": {"diagram": {
            "blocks": [{"name": "u", "type": "Inport"}, {"name": "d", "type": "UnitDelay"},
                       {"name": "y", "type": "Outport"}],
            "links": [{"from": "u", "to": "d"}, {"from": "d", "to": "y"}]}}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "one", "to": "s.in1"}, {"from": "sub", "to": "s.in2"}, {"from": "s", "to": ["sub", "log"]})",
      R"({"dt": 0.1, "t_final": 0.4})")));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  for (int k = 0; k <= 4; ++k) EXPECT_DOUBLE_EQ(m(k, 1), k + 1.0) << "k = " << k;

  // The same loop through a Gain inside instead of the delay is algebraic, named by path.
  const Error e = expect_error([] {
    compile_text(diagram(
        R"({"name": "one", "type": "Constant", "params": {"value": 1}}, {"name": "s", "type": "Sum"},
           {"name": "sub", "type": "Subsystem", "params": {"diagram": {
              "blocks": [{"name": "u", "type": "Inport"}, {"name": "d", "type": "Gain"}, {"name": "y", "type": "Outport"}],
              "links": [{"from": "u", "to": "d"}, {"from": "d", "to": "y"}]}}})",
        R"({"from": "one", "to": "s.in1"}, {"from": "sub", "to": "s.in2"}, {"from": "s", "to": "sub"})"));
  });
  const std::string what = e.what();
  EXPECT_NE(what.find("algebraic loop"), std::string::npos) << what;
  EXPECT_TRUE(what.find("s -> sub/d -> s") != std::string::npos || what.find("sub/d -> s -> sub/d") != std::string::npos)
      << what;
}

TEST(Subsystem, NestedSinkLogsAsDottedPath) {
  TempDir dir;
  Simulator sim(compile_text(diagram(
      R"({"name": "outer", "type": "Subsystem", "params": {"diagram": {
            "blocks": [{"name": "inner", "type": "Subsystem", "params": {"diagram": {
                          "blocks": [{"name": "c", "type": "Constant", "params": {"value": 7}},
                                     {"name": "name", "type": "ToWorkspace"}],
                          "links": [{"from": "c", "to": "name"}]}}}]}}})",
      "", R"({"dt": 0.1, "t_final": 0.2})")));
  RunOptions options;
  options.out_dir = dir.path();
  ASSERT_TRUE(sim.run(options).completed);
  EXPECT_EQ(sim.logs().names(), std::vector<std::string>{"outer.inner.name"});
  const fs::path csv = dir.path() / "outer.inner.name.csv";
  ASSERT_TRUE(fs::exists(csv));
  const auto lines = read_lines(csv);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t,name_1");  // labels use the block's own name
  EXPECT_DOUBLE_EQ(sim.log("outer.inner.name")(2, 1), 7.0);
}

TEST(Subsystem, ErrorsInsideNameThePath) {
  // A size mismatch inside: the 2x2 matrix "/" input fed a 3x1 vector.
  const Error e = expect_error([] {
    compile_text(diagram(
        R"({"name": "v", "type": "Constant", "params": {"value": [1, 2, 3]}},
           {"name": "sub", "type": "Subsystem", "params": {"diagram": {
              "blocks": [{"name": "u", "type": "Inport"},
                         {"name": "m", "type": "Constant", "params": {"value": [[1, 0], [0, 1]]}},
                         {"name": "inv", "type": "Product", "params": {"ops": "/*", "multiplication": "matrix"}},
                         {"name": "y", "type": "Outport"}],
              "links": [{"from": "m", "to": "inv.in1"}, {"from": "u", "to": "inv.in2"}, {"from": "inv", "to": "y"}]}}},
           {"name": "log", "type": "ToWorkspace"})",
        R"({"from": "v", "to": "sub"}, {"from": "sub", "to": "log"})"));
  });
  const std::string what = e.what();
  EXPECT_EQ(e.where().block, "sub/inv") << what;
  EXPECT_NE(what.find("sub/inv"), std::string::npos) << what;

  // An unknown parameter inside: path, parameter and did-you-mean.
  const Error e2 = expect_error([] {
    compile_text(diagram(
        R"({"name": "sub", "type": "Subsystem", "params": {"diagram": {
              "blocks": [{"name": "inv", "type": "Gain", "params": {"gian": 2}},
                         {"name": "c", "type": "Constant", "params": {"value": 1}}],
              "links": [{"from": "c", "to": "inv"}]}}})",
        ""));
  });
  const std::string what2 = e2.what();
  EXPECT_EQ(e2.where().block, "sub/inv") << what2;
  EXPECT_EQ(e2.where().parameter, "gian") << what2;
  EXPECT_NE(what2.find("did you mean 'gain'?"), std::string::npos) << what2;
  EXPECT_GT(e2.where().line, 0) << what2;
}

}  // namespace
}  // namespace blockrun::testing
