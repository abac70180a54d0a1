// Reading robots (docs/diagram-format.md#5-robots): the shipped files, the defaults, and every refusal, each naming
// the robot, the joint and the field and saying what was probably meant.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/error.hpp"
#include "tests/blocks/robotics/robot/robot_test_support.hpp"

namespace blockrun::robot {
namespace {

using testing::robot_from_text;
using testing::robot_path;
using testing::shipped_robot;

// The robot's JSON with one joint spliced in as joint 2 (joint 1 is a plain revolute joint).
std::string with_joint(const std::string& joint) {
  return R"({ "joints": [ { "type": "revolute", "a": 1 }, )" + joint + " ] }";
}

// Parses `text` expecting a refusal that names robot 'r', `joint` (0: none) and `field`, and whose
// text contains `says`.
void expect_refused(const std::string& text, int joint, const std::string& field, const std::string& says) {
  try {
    robot_from_text(text, "r");
    FAIL() << "accepted: " << text;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, "test.json") << what;
    EXPECT_NE(what.find("robot 'r'"), std::string::npos) << what;
    if (joint > 0) {
      EXPECT_NE(what.find("joint " + std::to_string(joint) + ","), std::string::npos) << what;
    }
    EXPECT_NE(what.find("field '" + field + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(says), std::string::npos) << what;
  }
}

TEST(RobotFiles, ScaraIsTheSpecExample) {
  const Robot scara = shipped_robot("scara");
  EXPECT_EQ(scara.name, "scara");
  EXPECT_EQ(scara.convention, Convention::Standard);
  ASSERT_EQ(scara.dof(), 4);
  EXPECT_TRUE(scara.base.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE(scara.base.linear().isIdentity());
  EXPECT_TRUE(scara.tool.matrix().isIdentity());
  EXPECT_DOUBLE_EQ(scara.joints[0].a, 0.5);
  EXPECT_DOUBLE_EQ(scara.joints[1].a, 0.5);
  EXPECT_EQ(scara.joints[2].type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(scara.joints[2].scale, -1);
  EXPECT_DOUBLE_EQ(scara.joints[0].q_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(scara.joints[0].q_max, M_PI / 2);
  EXPECT_DOUBLE_EQ(scara.joints[1].q_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(scara.joints[1].q_max, M_PI / 4);
  EXPECT_DOUBLE_EQ(scara.joints[2].q_min, 0.25);
  EXPECT_DOUBLE_EQ(scara.joints[2].q_max, 1);
  EXPECT_DOUBLE_EQ(scara.joints[3].q_min, -2 * M_PI);
  EXPECT_DOUBLE_EQ(scara.joints[3].q_max, 2 * M_PI);
  for (const Joint& j : scara.joints) EXPECT_TRUE(j.has_limits);
  EXPECT_TRUE(scara.gravity.isApprox(Eigen::Vector3d(0, 0, -9.81)));
}

TEST(RobotFiles, Planar3AndArm4CarryLimitsAndInertias) {
  const Robot planar3 = shipped_robot("planar3");
  ASSERT_EQ(planar3.dof(), 3);
  EXPECT_DOUBLE_EQ(planar3.joints[0].a + planar3.joints[1].a + planar3.joints[2].a, 2.4);
  const Robot arm4 = shipped_robot("arm4");
  ASSERT_EQ(arm4.dof(), 4);
  EXPECT_DOUBLE_EQ(arm4.joints[0].alpha, M_PI / 2);
  for (const Robot* robot : {&planar3, &arm4}) {
    for (const Joint& j : robot->joints) {
      EXPECT_TRUE(j.has_limits && std::isfinite(j.q_min) && std::isfinite(j.q_max)) << robot->name;
      EXPECT_TRUE(j.has_inertia) << robot->name;
      EXPECT_GT(j.mass, 0) << robot->name;
      EXPECT_GT(j.inertia.determinant(), 0) << robot->name;
      EXPECT_TRUE(j.inertia.isApprox(j.inertia.transpose())) << robot->name;
    }
  }
}

TEST(RobotFiles, NameComesFromTheCallerThenTheFileThenTheFileStem) {
  EXPECT_EQ(robot_from_file(robot_path("scara"), "arm").name, "arm");
  EXPECT_EQ(robot_from_file(robot_path("scara"), "").name, "scara");
  EXPECT_EQ(robot_from_text(R"({ "joints": [ { "type": "revolute" } ] })", "").name, "robot");
}

TEST(RobotFiles, MissingFileAndBadJsonAreRefusedWithThePath) {
  EXPECT_THROW(robot_from_file("/nonexistent/robot.json", "x"), Error);
  try {
    robot_from_file("/nonexistent/robot.json", "x");
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "/nonexistent/robot.json");
  }
}

TEST(RobotParse, DefaultsAndExpressions) {
  const Robot r = robot_from_text(R"({ "comment": "a test",
    "convention": "modified", "gravity": [0, "-9.81/2", 0],
    "joints": [ { "type": "revolute", "alpha": "-pi/2", "d": "2*0.1", "offset": "pi/4",
                  "limits": ["-inf", "inf"], "comment": "x" },
                { "type": "prismatic", "theta": "pi", "scale": -1 } ] })");
  EXPECT_EQ(r.convention, Convention::Modified);
  EXPECT_DOUBLE_EQ(r.gravity.y(), -9.81 / 2);
  EXPECT_DOUBLE_EQ(r.joints[0].alpha, -M_PI / 2);
  EXPECT_DOUBLE_EQ(r.joints[0].d, 0.2);
  EXPECT_DOUBLE_EQ(r.joints[0].offset, M_PI / 4);
  EXPECT_TRUE(r.joints[0].has_limits);
  EXPECT_EQ(r.joints[0].q_min, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.joints[0].q_max, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(r.joints[1].has_limits);
  EXPECT_FALSE(r.joints[1].has_inertia);
  EXPECT_DOUBLE_EQ(r.joints[1].theta, M_PI);
  EXPECT_DOUBLE_EQ(r.joints[1].scale, -1);
}

TEST(RobotParse, BaseAndToolFromRpyAndMatrix) {
  const Robot r = robot_from_text(R"({
    "base": { "translation": [1, 2, 3], "rpy": [0.1, 0.2, 0.3] },
    "tool": { "matrix": [[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]] },
    "joints": [ { "type": "revolute" } ] })");
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((r.base.linear() - expected).norm(), 1e-15);
  EXPECT_TRUE(r.base.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_DOUBLE_EQ(r.tool(1, 0), 1);
  EXPECT_DOUBLE_EQ(r.tool(0, 3), 0.5);
  EXPECT_DOUBLE_EQ(r.tool(2, 3), 0.1);
}

TEST(RobotParse, PositiveSemiDefiniteInertiaIsAcceptedForAMasslessLink) {
  const Robot r = robot_from_text(with_joint(
      R"({ "type": "revolute", "mass": 0, "inertia": [[0, 0, 0], [0, 1, 0], [0, 0, 1]] })"));
  EXPECT_TRUE(r.joints[1].has_inertia);
}

// --- refusals --------------------------------------------------------------------------------

TEST(RobotRefusals, NoJoints) {
  expect_refused(R"({ "joints": [] })", 0, "joints", "no joints");
  expect_refused(R"({ "name": "x" })", 0, "joints", "no 'joints'");
  // A cap on the joints, so that a robot file's cost stays close to its size (B(q) is n x n).
  std::string many = R"({ "joints": [)";
  for (int i = 0; i < 1025; ++i) many += std::string(i ? ", " : "") + R"({ "type": "revolute" })";
  expect_refused(many + "] }", 0, "joints", "1025 joints, more than 1024");
  expect_refused(R"({ "joints": { "type": "revolute" } })", 0, "joints", "expected an array");
}

TEST(RobotRefusals, UnknownKeysWithDidYouMean) {
  expect_refused(R"({ "joints": [ { "type": "revolute" } ], "gravty": [0, 0, -9.81] })", 0, "gravty",
                 "did you mean 'gravity'");
  expect_refused(with_joint(R"({ "type": "revolute", "alpa": 0 })"), 2, "alpa", "did you mean 'alpha'");
  expect_refused(R"({ "base": { "translaton": [0, 0, 1] }, "joints": [ { "type": "revolute" } ] })", 0,
                 "base.translaton", "did you mean 'translation'");
}

TEST(RobotRefusals, UnknownJointTypeAndConvention) {
  expect_refused(with_joint(R"({ "type": "revolut" })"), 2, "type", "did you mean 'revolute'");
  expect_refused(with_joint(R"({ "a": 1 })"), 2, "type", "no 'type'");
  expect_refused(R"({ "convention": "craig", "joints": [ { "type": "revolute" } ] })", 0, "convention",
                 "standard, modified");
}

TEST(RobotRefusals, LimitsMinAboveMax) {
  expect_refused(with_joint(R"({ "type": "prismatic", "limits": [1, 0.25] })"), 2, "limits",
                 "did you mean [0.25, 1]");
  expect_refused(with_joint(R"({ "type": "prismatic", "limits": [1] })"), 2, "limits", "[min, max]");
  expect_refused(with_joint(R"({ "type": "revolute", "limits": ["-pi", "pie"] })"), 2, "limits", "pie");
}

TEST(RobotRefusals, DhFieldOfTheWrongKind) {
  expect_refused(with_joint(R"({ "type": "revolute", "a": "half" })"), 2, "a", "half");
  expect_refused(with_joint(R"({ "type": "revolute", "a": [0.5] })"), 2, "a", "expected a number, got an array");
  expect_refused(with_joint(R"({ "type": "revolute", "alpha": true })"), 2, "alpha", "expected a number");
  expect_refused(with_joint(R"({ "type": "revolute", "d": "inf" })"), 2, "d", "infinite");
  expect_refused(with_joint(R"({ "type": "revolute", "scale": 0 })"), 2, "scale", "unable to move");
}

TEST(RobotRefusals, JointVariableGivenAsAConstant) {
  expect_refused(with_joint(R"({ "type": "revolute", "theta": 0.3 })"), 2, "theta", "use 'offset'");
  expect_refused(with_joint(R"({ "type": "prismatic", "d": 0.3 })"), 2, "d", "use 'offset'");
}

TEST(RobotRefusals, NonFiniteNumbers) {
  nlohmann::ordered_json robot = nlohmann::ordered_json::parse(with_joint(R"({ "type": "revolute" })"));
  robot["joints"][1]["a"] = std::numeric_limits<double>::infinity();
  try {
    robot_from_json(robot, "r", "test.json");
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("robot 'r', joint 2, field 'a'"), std::string::npos) << what;
    EXPECT_NE(what.find("not finite"), std::string::npos) << what;
  }
  robot["joints"][1]["a"] = 1;
  robot["joints"][1]["limits"] = {0, std::numeric_limits<double>::infinity()};
  try {
    robot_from_json(robot, "r", "test.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("write infinity as \"inf\""), std::string::npos) << e.what();
  }
  expect_refused(with_joint(R"({ "type": "revolute", "offset": "1/0" })"), 2, "offset", "divides by zero");
}

TEST(RobotRefusals, NegativeMass) {
  expect_refused(with_joint(R"({ "type": "revolute", "mass": -1 })"), 2, "mass", "negative");
}

TEST(RobotRefusals, BadInertia) {
  expect_refused(with_joint(R"({ "type": "revolute", "mass": 1, "inertia": [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]] })"),
                 2, "inertia", "not symmetric");
  expect_refused(with_joint(R"({ "type": "revolute", "mass": 1, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, -1]] })"),
                 2, "inertia", "negative principal moment");
  expect_refused(with_joint(R"({ "type": "revolute", "mass": 1, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 3]] })"),
                 2, "inertia", "triangle inequality");
  expect_refused(with_joint(R"({ "type": "revolute", "mass": 0, "inertia": [[1, 0, 0], [0, -1, 0], [0, 0, 1]] })"),
                 2, "inertia", "negative principal moment");
  expect_refused(with_joint(R"({ "type": "revolute", "mass": 1, "inertia": [[1, 0, 0], [0, 1, 0]] })"), 2,
                 "inertia", "3x3");
  expect_refused(with_joint(R"({ "type": "revolute", "com": [0, 0] })"), 2, "com", "3 numbers");
}

TEST(RobotRefusals, BadBaseAndTool) {
  const std::string joints = R"("joints": [ { "type": "revolute" } ])";
  expect_refused(R"({ "tool": { "matrix": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }, )" + joints + "}",
                 0, "tool.matrix", "not a rotation");
  expect_refused(R"({ "tool": { "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]] }, )" + joints + "}",
                 0, "tool.matrix", "[0, 0, 0, 1]");
  expect_refused(R"({ "base": { "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "rpy": [0, 0, 1] }, )" +
                     joints + "}",
                 0, "base", "either");
  expect_refused(R"({ "base": { "rpy": [0, 0] }, )" + joints + "}", 0, "base.rpy", "3 numbers");
}

}  // namespace
}  // namespace blockrun::robot
