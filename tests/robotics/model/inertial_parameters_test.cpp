// The inertial fields of a robot (spec section 5: mass, com, inertia), beyond robot_parse_test's
// refusals: a negative mass that comes from an expression or a $NAME, the inertia checked against
// the mass whatever the order of the keys, every refusal naming robot, joint and field, and the
// shipped planar2 robots.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "blocks/robotics/model/robot.hpp"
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

std::string refusal(const std::string& text, const ExpressionScope& scope = empty_scope()) {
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
  const std::string what = refusal(R"({ "joints": [ { "type": "revolute", "a": 1, "mass": "1 - 2.5" } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'mass'")) << what;
  EXPECT_TRUE(contains(what, "mass -1.5 is negative")) << what;
}

TEST(InertialParameters, ANegativeMassFromAParameterIsRefused) {
  const std::string text = R"({ "joints": [ { "type": "revolute", "a": 1 },
                                             { "type": "revolute", "a": 1, "mass": "$m" } ] })";
  const MassScope negative(-3), positive(3);
  const std::string what = refusal(text, negative);
  EXPECT_TRUE(contains(what, "robot 'arm', joint 2, field 'mass'")) << what;
  EXPECT_TRUE(contains(what, "negative")) << what;
  const Robot ok = robot_from_json(Json::parse(text), "arm", "arm.json", positive);
  EXPECT_DOUBLE_EQ(ok.joints[1].mass, 3.0);
  EXPECT_TRUE(ok.joints[1].has_inertia);
  EXPECT_FALSE(ok.joints[0].has_inertia);
}

TEST(InertialParameters, TheInertiaIsCheckedAgainstTheMassWhateverTheKeyOrder) {
  // "inertia" before "mass": a singular inertia is still refused for a link with mass...
  std::string what = refusal(
      R"({ "joints": [ { "type": "revolute", "inertia": [[0, 0, 0], [0, 1, 0], [0, 0, 1]], "mass": 2 } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "not positive definite")) << what;
  // ... and a negative mass is refused at the mass, not blamed on the inertia.
  what = refusal(R"({ "joints": [ { "type": "revolute", "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "mass": -2 } ] })");
  EXPECT_TRUE(contains(what, "field 'mass'")) << what;
}

TEST(InertialParameters, NonSymmetricAndIndefiniteInertiasNameTheirJoint) {
  std::string what = refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1, "inertia": [[1, 0, 0.3], [0, 1, 0], [0.2, 0, 1]] },
      { "type": "revolute", "mass": 1 } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 1, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "not symmetric")) << what;
  // Symmetric, positive diagonal, but indefinite (eigenvalues 3, 0.5, -1): the diagonal alone
  // would not catch it.
  what = refusal(R"({ "joints": [
      { "type": "revolute", "mass": 1 },
      { "type": "revolute", "mass": 1, "inertia": [[1, 2, 0], [2, 1, 0], [0, 0, 0.5]] } ] })");
  EXPECT_TRUE(contains(what, "robot 'arm', joint 2, field 'inertia'")) << what;
  EXPECT_TRUE(contains(what, "not positive definite (smallest eigenvalue -1)")) << what;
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
