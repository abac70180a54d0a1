// Forward kinematics against poses worked out by hand at 0, 90 and 180 degrees, the frames used
// for drawing, the task vector and phi.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/error.hpp"
#include "tests/blocks/robotics/robot/robot_test_support.hpp"
#include "tests/support/support.hpp"

namespace blockrun::robot {
namespace {

using testing::shipped_robot;

constexpr double kExact = 1e-12;
using blockrun::test::kPi;

Eigen::Matrix3d rotz(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

void expect_pose(const Robot& robot, const Eigen::VectorXd& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const Eigen::Isometry3d T = forward_kinematics(robot, q);
  EXPECT_LT((T.translation() - p).norm(), kExact) << robot.name << " q = " << q.transpose() << "\n"
                                                  << T.matrix();
  EXPECT_LT((T.linear() - R).norm(), kExact) << robot.name << " q = " << q.transpose() << "\n" << T.matrix();
}

Eigen::VectorXd Q(std::initializer_list<double> values) {
  Eigen::VectorXd q(values.size());
  int i = 0;
  for (double v : values) q(i++) = v;
  return q;
}

// SCARA, base 1 m up, a1 = a2 = 0.5, d3 = -q3 (scale -1):
//   x = 0.5 c1 + 0.5 c12, y = 0.5 s1 + 0.5 s12, z = 1 - q3, R = Rotz(theta1 + theta2 + theta4).
TEST(ForwardKinematics, ScaraByHand) {
  const Robot scara = shipped_robot("scara");
  // Stretched along x, tool 0.5 m above the floor.
  expect_pose(scara, Q({0, 0, 0.5, 0}), {1, 0, 0.5}, Eigen::Matrix3d::Identity());
  // Turned 90 degrees at the shoulder: along y.
  expect_pose(scara, Q({kPi / 2, 0, 0.25, 0}), {0, 1, 0.75}, rotz(kPi / 2));
  // Elbow at 90: (0.5, 0) + 0.5 (0, 1).
  expect_pose(scara, Q({0, kPi / 2, 0.25, 0}), {0.5, 0.5, 0.75}, rotz(kPi / 2));
  // Shoulder at 180: folded back along -x; fully extended joint 3 touches the floor.
  expect_pose(scara, Q({kPi, 0, 1, 0}), {-1, 0, 0}, rotz(kPi));
  // 90 + 90 and a wrist at 180: (0, 0.5) + 0.5 (-1, 0); R = Rotz(2 pi) = I.
  expect_pose(scara, Q({kPi / 2, kPi / 2, 1, kPi}), {-0.5, 0.5, 0}, Eigen::Matrix3d::Identity());
  // The wrist turns the tool only.
  expect_pose(scara, Q({0, 0, 0.25, kPi / 2}), {1, 0, 0.75}, rotz(kPi / 2));
}

// Planar arm, links 1.0, 0.8, 0.6: x = sum a_i cos(theta_1 + .. + theta_i), y likewise with sin.
TEST(ForwardKinematics, Planar3ByHand) {
  const Robot planar3 = shipped_robot("planar3");
  expect_pose(planar3, Q({0, 0, 0}), {2.4, 0, 0}, Eigen::Matrix3d::Identity());
  expect_pose(planar3, Q({kPi / 2, 0, 0}), {0, 2.4, 0}, rotz(kPi / 2));
  // (1, 0) + 1.4 (0, 1)
  expect_pose(planar3, Q({0, kPi / 2, 0}), {1, 1.4, 0}, rotz(kPi / 2));
  // (1, 0) + 0.8 (0, 1) + 0.6 (-1, 0)
  expect_pose(planar3, Q({0, kPi / 2, kPi / 2}), {0.4, 0.8, 0}, rotz(kPi));
  // (-1, 0) + 0.8 (1, 0) + 0.6 (-1, 0), R = Rotz(3 pi) = Rotz(pi)
  expect_pose(planar3, Q({kPi, kPi, kPi}), {-0.8, 0, 0}, rotz(kPi));
}

// arm4: waist (d1 = 0.4, alpha1 = pi/2), upper arm 0.5, forearm 0.4, hand 0.15 with alpha4 = pi/2.
// At q = 0: A1 = Transz(0.4) Rotx(90) so x1 = x0, y1 = z0, z1 = -y0; links 2..4 extend along x1;
// hand R = Rotx(90) Rotx(90) = Rotx(180) = diag(1, -1, -1).
TEST(ForwardKinematics, Arm4ByHand) {
  const Robot arm4 = shipped_robot("arm4");
  const Eigen::Matrix3d rotx180 = Eigen::Vector3d(1, -1, -1).asDiagonal();
  expect_pose(arm4, Q({0, 0, 0, 0}), {1.05, 0, 0.4}, rotx180);
  // Waist at 90: everything turned about z0; R = Rotz(90) Rotx(180): x -> y, y -> x, z -> -z.
  Eigen::Matrix3d R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  expect_pose(arm4, Q({kPi / 2, 0, 0, 0}), {0, 1.05, 0.4}, R);
  // Shoulder at 90 turns about z1 = -y0: x2 = y1 = z0 (straight up), y2 = -x1 = -x0, z2 = -y0;
  // p = (0, 0, 0.4 + 0.5 + 0.4 + 0.15); hand: x4 = x2, y4 = z2, z4 = -y2 = x0.
  R << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  expect_pose(arm4, Q({0, kPi / 2, 0, 0}), {0, 0, 1.45}, R);
  // Elbow at 90: forearm and hand straight up from (0.5, 0, 0.4).
  expect_pose(arm4, Q({0, 0, kPi / 2, 0}), {0.5, 0, 0.95}, R);
  // Wrist at 90: hand up from (0.9, 0, 0.4).
  expect_pose(arm4, Q({0, 0, 0, kPi / 2}), {0.9, 0, 0.55}, R);
  // Wrist at 180: hand folded back to (0.75, 0, 0.4); R = Rotx(90) Rotz(180) Rotx(90) = diag(-1, -1, 1).
  R = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  expect_pose(arm4, Q({0, 0, 0, kPi}), {0.75, 0, 0.4}, R);
}

TEST(ForwardKinematics, ModifiedConventionMatchesTheStandardTableShiftedByOne) {
  // Standard a_i, alpha_i belong to the joint's far end; in Craig's table they move to the next
  // joint, the first joint gets a_0 = alpha_0 = 0 and the last a_n, alpha_n become the tool.
  const Robot arm4 = shipped_robot("arm4");
  Robot craig = arm4;
  craig.convention = Convention::Modified;
  for (int i = arm4.dof() - 1; i >= 0; --i) {
    craig.joints[i].a = i > 0 ? arm4.joints[i - 1].a : 0.0;
    craig.joints[i].alpha = i > 0 ? arm4.joints[i - 1].alpha : 0.0;
  }
  const Joint& last = arm4.joints.back();
  craig.tool = Eigen::Translation3d(last.a, 0, 0) * Eigen::AngleAxisd(last.alpha, Eigen::Vector3d::UnitX());
  std::mt19937 rng(7);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = testing::random_configuration(arm4, rng);
    EXPECT_LT((forward_kinematics(arm4, q).matrix() - forward_kinematics(craig, q).matrix()).norm(), kExact);
  }
}

TEST(ForwardKinematics, JointTransformsAreTheConventionsProducts) {
  Joint j;
  j.a = 0.3, j.alpha = 0.7, j.d = -0.2, j.scale = -2, j.offset = 0.1;
  const double q = 0.45, theta = -2 * q + 0.1;
  const Eigen::Isometry3d standard = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(0, 0, j.d) * Eigen::Translation3d(j.a, 0, 0) *
                                     Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d modified = Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()) *
                                     Eigen::Translation3d(j.a, 0, 0) *
                                     Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(0, 0, j.d);
  EXPECT_LT((joint_transform(j, Convention::Standard, q).matrix() - standard.matrix()).norm(), kExact);
  EXPECT_LT((joint_transform(j, Convention::Modified, q).matrix() - modified.matrix()).norm(), kExact);
  j.type = JointType::Prismatic;
  j.theta = 0.25;
  const Eigen::Isometry3d prismatic = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()) *
                                      Eigen::Translation3d(0, 0, -2 * q + 0.1) *
                                      Eigen::Translation3d(j.a, 0, 0) *
                                      Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX());
  EXPECT_LT((joint_transform(j, Convention::Standard, q).matrix() - prismatic.matrix()).norm(), kExact);
}

TEST(Kinematics, FramesForDrawingTheArm) {
  Kinematics kin(shipped_robot("arm4"));
  kin.update(Eigen::VectorXd::Zero(4));
  ASSERT_EQ(kin.frame_count(), 6);
  EXPECT_TRUE(kin.frame(0).matrix().isIdentity());
  EXPECT_LT((kin.frame(1).translation() - Eigen::Vector3d(0, 0, 0.4)).norm(), kExact);
  EXPECT_LT((kin.frame(2).translation() - Eigen::Vector3d(0.5, 0, 0.4)).norm(), kExact);
  EXPECT_LT((kin.frame(3).translation() - Eigen::Vector3d(0.9, 0, 0.4)).norm(), kExact);
  EXPECT_LT((kin.frame(4).translation() - Eigen::Vector3d(1.05, 0, 0.4)).norm(), kExact);
  EXPECT_TRUE(kin.pose().isApprox(kin.frame(5)));

  Kinematics scara(shipped_robot("scara"));
  scara.update(Eigen::Vector4d(0, 0, 0.5, 0));
  EXPECT_LT((scara.frame(0).translation() - Eigen::Vector3d(0, 0, 1)).norm(), kExact);  // the base
  EXPECT_LT((scara.frame(2).translation() - Eigen::Vector3d(1, 0, 1)).norm(), kExact);
  EXPECT_LT((scara.frame(3).translation() - Eigen::Vector3d(1, 0, 0.5)).norm(), kExact);
}

TEST(Kinematics, ScaraTaskVectorIsThePositionAndTheSumOfAngles) {
  Kinematics kin(shipped_robot("scara"), task_from_names({"x", "y", "z", "phi"}));
  const Eigen::Vector4d q(0.3, -0.7, 0.6, 1.1);
  kin.update(q);
  Eigen::Vector4d x;
  kin.task(x);
  EXPECT_NEAR(x(0), 0.5 * std::cos(0.3) + 0.5 * std::cos(0.3 - 0.7), kExact);
  EXPECT_NEAR(x(1), 0.5 * std::sin(0.3) + 0.5 * std::sin(0.3 - 0.7), kExact);
  EXPECT_NEAR(x(2), 1 - 0.6, kExact);
  EXPECT_NEAR(x(3), 0.3 - 0.7 + 1.1, kExact);

  Kinematics yz(shipped_robot("scara"), task_from_names({"phi", "z"}));
  yz.update(q);
  Eigen::Vector2d v;
  yz.task(v);
  EXPECT_NEAR(v(0), 0.7, kExact);
  EXPECT_NEAR(v(1), 0.4, kExact);
}

// phi is the angle the joints turn the end effector about base z: R(q) = Rotz(phi) R(theta = 0),
// with the signs of flipped axes (alpha = pi, an upside-down base) and offsets included.
TEST(Kinematics, PhiIsTheRotationAboutBaseZ) {
  const Robot flipped = testing::robot_from_text(R"({
    "base": { "translation": [0, 0, 2], "rpy": ["pi", 0, 0.3] },
    "tool": { "rpy": [0, 0, 0.2] },
    "joints": [
      { "type": "revolute", "a": 0.4, "alpha": "pi", "offset": 0.5 },
      { "type": "revolute", "a": 0.3, "alpha": 0, "scale": -1 },
      { "type": "prismatic", "theta": 0.1 },
      { "type": "revolute", "a": 0.2, "alpha": "-pi", "d": 0.1 }
    ] })", "flipped");
  Kinematics kin(flipped, task_from_names({"phi"}));
  // At theta = 0 (q1 = -0.5 cancels the offset).
  kin.update(Eigen::Vector4d(-0.5, 0, 0.3, 0));
  EXPECT_NEAR(kin.phi(), 0, kExact);
  const Eigen::Matrix3d R0 = kin.pose().linear();
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = testing::random_configuration(flipped, rng);
    kin.update(q);
    // Joint axes in the base: z1 = -z (upside-down base), z2 = +z (alpha1 = pi), z4 = +z.
    const double theta1 = q(0) + 0.5, theta2 = -q(1), theta4 = q(3);
    EXPECT_NEAR(kin.phi(), -theta1 + theta2 + theta4, kExact);
    EXPECT_LT((kin.pose().linear() - rotz(kin.phi()) * R0).norm(), 1e-12);
  }
}

TEST(Kinematics, PhiIsRefusedOnArm4WithTheReason) {
  try {
    Kinematics kin(shipped_robot("arm4"), task_from_names({"x", "y", "phi"}));
    FAIL() << "phi accepted on arm4";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'phi'"), std::string::npos) << what;
    EXPECT_NE(what.find("parallel to the base z axis"), std::string::npos) << what;
    EXPECT_NE(what.find("robot 'arm4', joint 1 has alpha = 1.5708"), std::string::npos) << what;
  }
  // A base that tilts z is refused too; x, y, z alone are fine.
  Robot tilted = shipped_robot("planar3");
  tilted.base.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NE(why_phi_is_undefined(tilted).find("base that tilts"), std::string::npos);
  EXPECT_EQ(why_phi_is_undefined(shipped_robot("planar3")), "");
  EXPECT_NO_THROW(Kinematics(shipped_robot("arm4"), default_task()));
}

TEST(Kinematics, TaskNamesAreChecked) {
  EXPECT_EQ(task_from_names({"x", "phi"}), (Task{TaskCoordinate::X, TaskCoordinate::Phi}));
  try {
    task_from_names({"x", "ph"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'phi'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(task_from_names({"x", "x"}), Error);
  EXPECT_THROW(task_from_names({}), Error);
}

}  // namespace
}  // namespace blockrun::robot
