// Bad robotics input, through the library (Error kind, message, where) and through the CLI
// (exit status 2 for a refusal, 1 for a failure during the run).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "robotics_diagram_support.hpp"

using namespace robotics_diagrams;
namespace fs = std::filesystem;

namespace {

Json base_diagram(double dt, double t_final) {
  return {{"blockrun", 1},
          {"name", "bad"},
          {"simulation", {{"dt", dt}, {"t_final", t_final}}},
          {"robots", {{"scara", source_path("diagrams/robots/scara.json")}, {"arm4", source_path("diagrams/robots/arm4.json")}}}};
}

// A diagram: Constant q -> DirectKinematics (robot, task) -> ToWorkspace.
Json fk_diagram(const std::string& robot, const Json& task, const Json& q) {
  Json d = base_diagram(0.001, 0.01);
  d["blocks"] = {{{"name", "q"}, {"type", "Constant"}, {"params", {{"value", q}}}},
                 {{"name", "fk"}, {"type", "DirectKinematics"}, {"params", {{"robot", robot}, {"task", task}}}},
                 {{"name", "log"}, {"type", "ToWorkspace"}}};
  d["links"] = {{{"from", "q"}, {"to", "fk.q"}}, {{"from", "fk.x"}, {"to", "log"}}};
  return d;
}

// The SCARA's elbow turns at 1 rad/s from theta2 = -0.5: stretched (J singular) at t = 0.5 exactly.
Json singular_diagram() {
  Json d = base_diagram(0.125, 1.0);
  d["blocks"] = {
      {{"name", "rate"}, {"type", "Constant"}, {"params", {{"value", {0, 1, 0, 0}}}}},
      {{"name", "q"}, {"type", "DiscreteIntegrator"}, {"params", {{"initial", {0.3, -0.5, 0.5, 0}}}}},
      {{"name", "jac"}, {"type", "JacobianSubsystem"}, {"params", {{"robot", "scara"}, {"task", {"x", "y", "z", "phi"}}}}},
      {{"name", "v"}, {"type", "Constant"}, {"params", {{"value", {1, 0, 0, 0}}}}},
      {{"name", "qdot"}, {"type", "Product"}, {"params", {{"ops", "/*"}, {"multiplication", "matrix"}}}},
      {{"name", "log"}, {"type", "ToWorkspace"}}};
  d["links"] = {{{"from", "rate"}, {"to", "q"}},
                {{"from", "q"}, {"to", "jac.q"}},
                {{"from", "jac.J"}, {"to", "qdot.in1"}},
                {{"from", "v"}, {"to", "qdot.in2"}},
                {{"from", "qdot"}, {"to", "log"}}};
  return d;
}

blockrun::Error compile_error(const Json& d) {
  try {
    const auto model = blockrun::load_diagram_text(d.dump(2), source_path("tests/diagrams/bad.json"), registry());
    blockrun::compile(*model, registry());
  } catch (const blockrun::Error& e) {
    return e;
  }
  ADD_FAILURE() << "compiled";
  return blockrun::Error("none");
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Cli {
  int status = -1;
  std::string output;
};

// Runs the blockrun CLI of this build on the diagram; status -1 if the CLI is not built.
Cli run_cli(const Json& d, const std::string& name) {
  const fs::path exe = fs::path(BLOCKRUN_BINARY_DIR) / "blockrun";
  if (!fs::exists(exe)) return {};
  const fs::path dir = fs::temp_directory_path() / ("blockrun_robotics_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".json"), out = dir / (name + ".txt");
  std::ofstream(file) << d.dump(2);
  const std::string command = exe.string() + " " + file.string() + " --out " + (dir / name).string() + " > " +
                              out.string() + " 2>&1";
  const int raw = std::system(command.c_str());
  Cli cli;
  cli.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -2;
  std::ifstream in(out);
  cli.output.assign(std::istreambuf_iterator<char>(in), {});
  return cli;
}

}  // namespace

TEST(RoboticsRefusals, PhiOnArm4IsRefusedWithTheReason) {
  const Json d = fk_diagram("arm4", {"x", "y", "z", "phi"}, {0, 0, 0, 0});
  const blockrun::Error e = compile_error(d);
  EXPECT_EQ(e.kind(), blockrun::Error::Kind::Refused);
  EXPECT_EQ(e.where().block, "fk");
  EXPECT_EQ(e.where().parameter, "task");
  EXPECT_TRUE(has(e.message(), "parallel to the base z axis")) << e.what();
  EXPECT_TRUE(has(e.message(), "robot 'arm4', joint 1 has alpha")) << e.what();
  const Cli cli = run_cli(d, "phi_arm4");
  if (cli.status == -1) GTEST_SKIP() << "the blockrun CLI is not built";
  EXPECT_EQ(cli.status, 2) << cli.output;
  EXPECT_TRUE(has(cli.output, "phi")) << cli.output;
}

TEST(RoboticsRefusals, UnknownRobotNameSuggestsTheNearOne) {
  const Json d = fk_diagram("scarra", {"x", "y", "z"}, {0, 0, 0.5, 0});
  const blockrun::Error e = compile_error(d);
  EXPECT_TRUE(has(e.message(), "unknown robot 'scarra'")) << e.what();
  EXPECT_TRUE(has(e.hint(), "did you mean 'scara'")) << e.what();
  const Cli cli = run_cli(d, "unknown_robot");
  if (cli.status == -1) GTEST_SKIP() << "the blockrun CLI is not built";
  EXPECT_EQ(cli.status, 2) << cli.output;
  EXPECT_TRUE(has(cli.output, "scara")) << cli.output;
}

TEST(RoboticsRefusals, QOfTheWrongSizeNamesTheRobotsJointCount) {
  const Json d = fk_diagram("scara", {"x", "y", "z"}, {0, 0, 0.5});
  const blockrun::Error e = compile_error(d);
  EXPECT_TRUE(has(e.message(), "q is 3x1 but robot 'scara' has 4 joints")) << e.what();
  EXPECT_TRUE(has(e.message(), "'q.out'")) << e.what();  // the source
  EXPECT_EQ(e.where().port, "q");
  const Cli cli = run_cli(d, "q_size");
  if (cli.status == -1) GTEST_SKIP() << "the blockrun CLI is not built";
  EXPECT_EQ(cli.status, 2) << cli.output;
  EXPECT_TRUE(has(cli.output, "has 4 joints")) << cli.output;
}

TEST(RoboticsRefusals, SingularJacobianUnderDivideStopsTheRunWithTimeAndBlock) {
  const Json d = singular_diagram();
  const auto model = blockrun::load_diagram_text(d.dump(2), source_path("tests/diagrams/singular.json"), registry());
  blockrun::Simulator sim(blockrun::compile(*model, registry()));
  const blockrun::RunResult result = sim.run();
  ASSERT_FALSE(result.completed);
  ASSERT_TRUE(result.failure.has_value());
  const blockrun::Error& e = *result.failure;
  EXPECT_EQ(e.kind(), blockrun::Error::Kind::RunFailed);
  EXPECT_EQ(e.where().block, "qdot");
  EXPECT_TRUE(has(e.message(), "singular")) << e.what();
  EXPECT_TRUE(has(e.message(), "step 4 (t = 0.5)")) << e.what();
  EXPECT_EQ(sim.log("log").rows(), 4) << "the steps before the failure are logged";
  const Cli cli = run_cli(d, "singular");
  if (cli.status == -1) GTEST_SKIP() << "the blockrun CLI is not built";
  EXPECT_EQ(cli.status, 1) << cli.output;
  EXPECT_TRUE(has(cli.output, "qdot")) << cli.output;
  EXPECT_TRUE(has(cli.output, "t = 0.5")) << cli.output;
}

TEST(RoboticsRefusals, ShippedDiagramsAllCompile) {
  for (const char* name : {"scara/jacobian_inverse.json", "scara/jacobian_transpose.json",
                           "scara/pseudo_inverse_wrist_high.json", "scara/pseudo_inverse_wrist_low.json",
                           "lecture/forward_kinematics_scara.json", "lecture/forward_kinematics_planar3.json",
                           "lecture/forward_kinematics_arm4.json", "lecture/planar3_manipulability.json"}) {
    const auto model = blockrun::load_diagram(source_path(std::string("diagrams/") + name), registry());
    EXPECT_NO_THROW(blockrun::compile(*model, registry())) << name;
  }
}
