// The inertial fields of a robot (docs/diagram-format.md#5-robots: mass, com, inertia), beyond robot_parse_test's
// refusals: a negative mass that comes from an expression or a $NAME, the inertia checked against
// the mass whatever the order of the keys, every refusal naming robot, joint and field, and the
// shipped planar2 robots.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"
#include "engine/expression.hpp"

namespace blockrun::robot {
namespace {

using Json = nlohmann::ordered_json;

// A scope with one scalar, $m.
class MassScope final : public ExpressionScope {
 public:
  explicit MassScope(double m) : m_(m) {}
  std::optional<double> scalar(const std::string& name) const override {
    if (name == "m") return m_;
    return std::nullopt;
  }
  std::vector<std::string> names() const override { return {"m"}; }

 private:
  double m_;
};

std::string inertia_refusal(const std::string& text, const ExpressionScope& scope = empty_scope()) {
  try {
    robot_from_json(Json::parse(text), "arm", "arm.json", scope);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(InertialParameters, ANegativeMassFromAnExpressionIsRefused) {
  const std::string what = inertia_refusal(R"({ "joints": [ { "type": "revolute", "a": 1, "mass": "1 - 2.5" } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'mass'")) << what;
  EXPECT_TRUE(contains(what, "mass -1.5 is negative")) << what;
}

TEST(InertialParameters, ANegativeMassFromAParameterIsRefused) {
  const std::string text = R"({ "joints": [ { "type": "revolute", "a": 1 },
                                             { "type": "revolute", "a": 1, "mass": "$m" } ] })";
  const MassScope negative(-3), positive(3);
  const std::string what = inertia_refusal(text, negative);
  EXPECT_TRUE(contains(what, "robot 'arm', joint 2, field 'mass'")) << what;
  EXPECT_TRUE(contains(what, "negative")) << what;
  const Robot ok = robot_from_json(Json::parse(text), "arm", "arm.json", positive);
  EXPECT_DOUBLE_EQ(ok.joints[1].mass, 3.0);
  EXPECT_TRUE(ok.joints[1].has_inertia);
  EXPECT_FALSE(ok.joints[0].has_inertia);
}

TEST(InertialParameters, TheInertiaIsCheckedWhateverTheKeyOrder) {
  // "inertia" before "mass": a physical but singular inertia (a thin rod along x: principal
  // moments 0, 1, 1) is accepted for a link with mass...
  const Robot rod = robot_from_json(
      Json::parse(R"({ "joints": [ { "type": "revolute", "inertia": [[0, 0, 0], [0, 1, 0], [0, 0, 1]], "mass": 2 } ] })"),
      "arm", "arm.json");
  EXPECT_DOUBLE_EQ(rod.joints[0].mass, 2.0);
  EXPECT_DOUBLE_EQ(rod.joints[0].inertia(1, 1), 1.0);
  // ... and a negative mass is refused at the mass, not blamed on the inertia.
  const std::string what =
      inertia_refusal(R"({ "joints": [ { "type": "revolute", "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "mass": -2 } ] })");
  EXPECT_TRUE(contains(what, "field 'mass'")) << what;
}

// A physical inertia about the centre of mass is symmetric positive
// semi-definite with principal moments that satisfy the triangle inequality; the zero matrix (a
// point mass) and a zero mass with zero inertia (a massless link) are physical.
TEST(InertialParameters, AZeroInertiaIsAPointMass) {
  const Robot r = robot_from_json(Json::parse(R"({ "joints": [
      { "type": "revolute", "a": 1, "mass": 5, "com": [-0.5, 0, 0], "inertia": [[0, 0, 0], [0, 0, 0], [0, 0, 0]] } ] })"),
                                  "arm", "arm.json");
  EXPECT_TRUE(r.joints[0].has_inertia);
  EXPECT_DOUBLE_EQ(r.joints[0].mass, 5.0);
  EXPECT_TRUE(r.joints[0].inertia.isZero(0));
}

TEST(InertialParameters, AZeroMassWithZeroInertiaIsAMasslessLink) {
  const Robot r = robot_from_json(Json::parse(R"({ "joints": [
      { "type": "revolute", "a": 1, "mass": 1, "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]] },
      { "type": "revolute", "a": 0, "mass": 0, "inertia": [[0, 0, 0], [0, 0, 0], [0, 0, 0]] } ] })"),
                                  "arm", "arm.json");
  EXPECT_TRUE(r.joints[1].has_inertia);
  EXPECT_EQ(r.joints[1].mass, 0.0);
  EXPECT_TRUE(r.joints[1].inertia.isZero(0));
}

TEST(InertialParameters, AnAsymmetricInertiaIsRefusedWithItsTwoEntries) {
  const std::string what = inertia_refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1 },
      { "type": "revolute", "mass": 1, "inertia": [[1, 0, 0], [0, 1, 0.25], [0, 0.5, 1]] } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 2, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "not symmetric: inertia[2][3] = 0.25 but inertia[3][2] = 0.5")) << what;
}

TEST(InertialParameters, ANegativePrincipalMomentIsRefusedWithTheMoments) {
  // Symmetric with a positive diagonal, but its eigenvalues are -1, 0.5, 3 (the diagonal alone
  // would not show it): [[1, 2], [2, 1]] has 3 and -1.
  const std::string what = inertia_refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1, "inertia": [[1, 2, 0], [2, 1, 0], [0, 0, 0.5]] } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "negative principal moment: principal moments (eigenvalues) -1, 0.5, 3")) << what;
}

TEST(InertialParameters, ATriangleInequalityViolationIsRefusedWithTheSum) {
  // Positive definite, yet no body has moments 1, 2, 4 (1 + 2 < 4); rotated, so that the check
  // is on the principal moments, not the diagonal: Rx(45 deg) diag(1, 2, 4) Rx(45 deg)^T has the
  // diagonal 1, 3, 3, which would pass (1 + 3 >= 3).
  const std::string text = R"({ "joints": [ { "type": "revolute", "mass": 1,
                                "inertia": [[1, 0, 0], [0, 3, -1], [0, -1, 3]] } ] })";
  const std::string what = inertia_refusal(text);
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "triangle inequality")) << what;
  EXPECT_TRUE(contains(what, "principal moments (eigenvalues) 1, 2, 4")) << what;
  EXPECT_TRUE(contains(what, "1 + 2 < 4")) << what;
  // A flat plate sits on the boundary (I3 = I1 + I2) and is accepted, also when written with
  // 7 significant digits: 0.1234567 + 0.7654321 = 0.8888888 exactly, here 0.8888889.
  EXPECT_NO_THROW(robot_from_json(
      Json::parse(R"({ "joints": [ { "type": "revolute", "mass": 1,
                     "inertia": [[0.1234567, 0, 0], [0, 0.7654321, 0], [0, 0, 0.8888889]] } ] })"),
      "arm", "arm.json"));
  // Just beyond the tolerance (1e-6 of the largest entry) it is refused.
  EXPECT_TRUE(contains(inertia_refusal(R"({ "joints": [ { "type": "revolute", "mass": 1,
                     "inertia": [[0.1234567, 0, 0], [0, 0.7654321, 0], [0, 0, 0.8888910]] } ] })"),
                       "triangle inequality"));
}

TEST(InertialParameters, NonSymmetricAndIndefiniteInertiasNameTheirJoint) {
  std::string what = inertia_refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1, "inertia": [[1, 0, 0.3], [0, 1, 0], [0.2, 0, 1]] },
      { "type": "revolute", "mass": 1 } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "not symmetric")) << what;
  // Symmetric, positive diagonal, but indefinite (eigenvalues 3, 0.5, -1): the diagonal alone
  // would not catch it.
  what = inertia_refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1 },
      { "type": "revolute", "mass": 1, "inertia": [[1, 2, 0], [2, 1, 0], [0, 0, 0.5]] } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 2, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "negative principal moment")) << what;
  EXPECT_EQ(what.find("arm.json"), 0u) << what;  // and the file comes first
}

TEST(InertialParameters, ThePlanar2RobotsCarryValidInertias) {
  for (const char* name : {"planar2", "planar2_heavy"}) {
    const Robot r = robot_from_file(std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/" + name + ".json", "");
    EXPECT_EQ(r.name, name);
    ASSERT_EQ(r.dof(), 2);
    EXPECT_DOUBLE_EQ(r.gravity.y(), -9.81);
    for (const Joint& j : r.joints) {
      EXPECT_TRUE(j.has_inertia);
      EXPECT_GT(j.mass, 0);
      EXPECT_DOUBLE_EQ(j.com.x(), -0.5);  // the rod's middle, frame i at its far end
      EXPECT_TRUE(j.inertia.isApprox(j.inertia.transpose()));
      EXPECT_GT(j.inertia.determinant(), 0);
      // A uniform rod of length 1 m: Izz = m (3 r^2 + L^2)/12, r = 2 cm.
      EXPECT_NEAR(j.inertia(2, 2), j.mass * (3 * 0.02 * 0.02 + 1) / 12, 1e-12);
    }
  }
}

}  // namespace
}  // namespace blockrun::robot
