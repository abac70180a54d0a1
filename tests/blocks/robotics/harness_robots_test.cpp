// BlockHarness with robots (HarnessOptions::definitions): a robotics block tested on its own, as any
// other block, with the robot given inline or as a file.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::registry;
// A planar 2-link arm, standard DH: a1 = 1, a2 = 0.5.
const Json planar2 = Json::parse(R"({"name": "planar2", "convention": "standard", "joints": [
    {"type": "revolute", "a": 1, "alpha": 0, "d": 0},
    {"type": "revolute", "a": 0.5, "alpha": 0, "d": 0}]})");
std::string scara_file() { return std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/scara.json"; }
}  // namespace

TEST(HarnessRobots, DirectKinematicsOnAnInlineRobot) {
  BlockHarness h(registry(), "DirectKinematics", {{"robot", "arm"}, {"task", {"x", "y", "phi"}}}, {{2, 1}},
                 HarnessOptions{.definitions = {{"robots", {{"arm", planar2}}}}});
  EXPECT_EQ(h.output_size(0), (Size{3, 1}));
  // q = (pi/2, -pi/2): the first link along y, the second along x again:
  // x = cos(pi/2) + 0.5 cos(0) = 0.5, y = sin(pi/2) + 0.5 sin(0) = 1, phi = 0.
  h.set_input(0, Eigen::Vector2d(std::numbers::pi / 2, -std::numbers::pi / 2));
  const Eigen::MatrixXd x = h.output();
  EXPECT_NEAR(x(0), 0.5, 2e-16);  // cos(pi/2) is 6e-17 in doubles
  EXPECT_DOUBLE_EQ(x(1), 1.0);
  EXPECT_DOUBLE_EQ(x(2), 0.0);
}

TEST(HarnessRobots, JacobianOfTheShippedScaraFile) {
  BlockHarness h(registry(), "JacobianSubsystem", {{"robot", "scara"}, {"task", {"x", "y", "z", "phi"}}}, {{4, 1}},
                 HarnessOptions{.definitions = {{"robots", {{"scara", scara_file()}}}}});
  // At q = 0 the arm lies along x (a1 + a2 = 1): dx/dq1 = -y = 0, dy/dq1 = x = 1, dy/dq2 = a2 =
  // 0.5, dz/dq3 = -1 (d3 moves down), and phi = q1 + q2 + q4.
  h.set_input(0, Eigen::Vector4d(0, 0, 0.5, 0));
  Eigen::Matrix4d expected;
  expected << 0, 0, 0, 0,
              1, 0.5, 0, 0,
              0, 0, -1, 0,
              1, 1, 0, 1;
  EXPECT_EQ(h.output(), Eigen::MatrixXd(expected));
}

TEST(HarnessRobots, AnUnknownRobotIsRefusedWithTheNearestName) {
  try {
    BlockHarness h(registry(), "DirectKinematics", {{"robot", "scra"}}, {{4, 1}},
                   HarnessOptions{.definitions = {{"robots", {{"scara", scara_file()}}}}});
    FAIL() << "not refused";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown robot 'scra'"), std::string::npos) << what;
    EXPECT_NE(what.find("scara"), std::string::npos) << what;
  }
}

TEST(HarnessRobots, ABadRobotIsRefusedAsInADiagram) {
  Json bad = planar2;
  bad["joints"][1]["type"] = "revolut";
  try {
    BlockHarness h(registry(), "DirectKinematics", {{"robot", "arm"}}, {{2, 1}}, HarnessOptions{.definitions = {{"robots", {{"arm", bad}}}}});
    FAIL() << "not refused";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("joint 2"), std::string::npos) << what;
    EXPECT_NE(what.find("revolut"), std::string::npos) << what;
  }
}
