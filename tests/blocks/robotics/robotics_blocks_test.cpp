// The robotics blocks (docs/diagram-format.md#45-robotics) against the kinematics library and against hand values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "robotics_test_support.hpp"
#include "tests/support/support.hpp"

using namespace robotics_test;
using blockrun::Size;
namespace rb = blockrun::robot;

namespace {

using blockrun::test::kPi;

// The SCARA of the project: a1 = a2 = 0.5, base z = 1, z = 1 - q3, phi = q1 + q2 + q4.
Eigen::Vector4d scara_hand_x(const Eigen::Vector4d& q) {
  return {0.5 * std::cos(q(0)) + 0.5 * std::cos(q(0) + q(1)), 0.5 * std::sin(q(0)) + 0.5 * std::sin(q(0) + q(1)),
          1 - q(2), q(0) + q(1) + q(3)};
}
Eigen::Matrix4d scara_hand_J(const Eigen::Vector4d& q) {
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0)), s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  Eigen::Matrix4d J;
  J << -0.5 * s1 - 0.5 * s12, -0.5 * s12, 0, 0,
       0.5 * c1 + 0.5 * c12, 0.5 * c12, 0, 0,
       0, 0, -1, 0,
       1, 1, 0, 1;
  return J;
}
// The planar arm's tip Jacobian (task x, y), links 1.0, 0.8, 0.6.
Eigen::Matrix<double, 2, 3> planar3_hand_J(const Eigen::Vector3d& q) {
  const double l[3] = {1.0, 0.8, 0.6};
  double angle[3];
  angle[0] = q(0);
  angle[1] = q(0) + q(1);
  angle[2] = angle[1] + q(2);
  Eigen::Matrix<double, 2, 3> J = Eigen::Matrix<double, 2, 3>::Zero();
  for (int j = 0; j < 3; ++j)
    for (int i = j; i < 3; ++i) {
      J(0, j) -= l[i] * std::sin(angle[i]);
      J(1, j) += l[i] * std::cos(angle[i]);
    }
  return J;
}

const Eigen::Vector4d kScaraQ(0.3, -0.7, 0.4, 0.2);

}  // namespace

TEST(DirectKinematics, ScaraMatchesHandValuesAndTheLibrary) {
  const Outputs o = run_block("DirectKinematics", {{"robot", "scara"}, {"task", {"x", "y", "z", "phi"}}},
                              {{"q", kScaraQ}}, {{"x", {4, 1}}, {"T", {4, 4}}});
  EXPECT_LT((o.values[0] - scara_hand_x(kScaraQ)).norm(), 1e-14) << o.values[0].transpose();
  // T: rotation Rotz(phi), position as x.
  const Eigen::Isometry3d T = rb::forward_kinematics(load_robot("scara"), kScaraQ);
  EXPECT_LT((o.values[1] - T.matrix()).norm(), 1e-14);
  const double phi = kScaraQ(0) + kScaraQ(1) + kScaraQ(3);
  EXPECT_NEAR(o.values[1](0, 0), std::cos(phi), 1e-14);
  EXPECT_NEAR(o.values[1](1, 0), std::sin(phi), 1e-14);
  EXPECT_NEAR(o.values[1](2, 3), 0.6, 1e-14);
}

TEST(DirectKinematics, DefaultTaskIsXYZ) {
  const Outputs o = run_block("DirectKinematics", {{"robot", "arm4"}}, {{"q", Eigen::Vector4d::Zero()}}, {{"x", {3, 1}}});
  EXPECT_LT((o.values[0] - Eigen::Vector3d(1.05, 0, 0.4)).norm(), 1e-14) << o.values[0].transpose();
}

TEST(DirectKinematics, TaskOrderIsFollowed) {
  const Outputs o = run_block("DirectKinematics", {{"robot", "scara"}, {"task", {"phi", "z"}}}, {{"q", kScaraQ}},
                              {{"x", {2, 1}}});
  EXPECT_NEAR(o.values[0](0), -0.2, 1e-14);
  EXPECT_NEAR(o.values[0](1), 0.6, 1e-14);
}

TEST(DirectKinematics, UnusedPoseIsNotComputed) {
  // Constant q (4 values, nonzero) -> dut.x (4 values, nonzero); T (16 values, T(3,3) = 1) unread.
  const Json d = one_block_diagram("DirectKinematics", {{"robot", "scara"}, {"task", {"x", "y", "z", "phi"}}},
                                   {{"q", kScaraQ}}, {"x"});
  blockrun::Simulator sim(compile_text(d));
  ASSERT_TRUE(sim.run().completed);
  int nonzero = 0;
  for (double v : const_cast<blockrun::Program&>(sim.program()).arena()) nonzero += v != 0;
  EXPECT_EQ(nonzero, 8) << "T was computed although nothing reads it";
}

TEST(JacobianSubsystem, ScaraJacobianAndInverseMatchHandValues) {
  const Outputs o = run_block("JacobianSubsystem", {{"robot", "scara"}, {"task", {"x", "y", "z", "phi"}}},
                              {{"q", kScaraQ}}, {{"J", {4, 4}}, {"Jpinv", {4, 4}}});
  const Eigen::Matrix4d J = scara_hand_J(kScaraQ);
  EXPECT_LT((o.values[0] - J).norm(), 1e-14) << o.values[0];
  EXPECT_LT((o.values[1] - J.inverse()).norm(), 1e-12) << o.values[1];
}

TEST(JacobianSubsystem, RedundantPseudoInverseIsMoorePenrose) {
  const Eigen::Vector3d q(0.2, 0.5, 0.4);
  const Outputs o = run_block("JacobianSubsystem", {{"robot", "planar3"}, {"task", {"x", "y"}}}, {{"q", q}},
                              {{"J", {2, 3}}, {"Jpinv", {3, 2}}});
  const Eigen::MatrixXd J = planar3_hand_J(q);
  EXPECT_LT((o.values[0] - J).norm(), 1e-14);
  const Eigen::MatrixXd expected = J.transpose() * (J * J.transpose()).inverse();  // full row rank
  EXPECT_LT((o.values[1] - expected).norm(), 1e-12) << o.values[1];
}

TEST(JacobianSubsystem, DampedLeastSquares) {
  const Eigen::Vector3d q(0.2, 0.5, 0.4);
  const double lambda = 0.3;
  const Outputs o = run_block("JacobianSubsystem", {{"robot", "planar3"}, {"task", {"x", "y"}}, {"damping", lambda}},
                              {{"q", q}}, {{"Jpinv", {3, 2}}});
  const Eigen::MatrixXd J = planar3_hand_J(q);
  const Eigen::MatrixXd expected =
      J.transpose() * (J * J.transpose() + lambda * lambda * Eigen::Matrix2d::Identity()).inverse();
  EXPECT_LT((o.values[0] - expected).norm(), 1e-12);
}

TEST(JacobianSubsystem, GeometricIsSixByNWithItsInverse) {
  const Eigen::Vector4d q(0.3, 0.4, -0.8, 0.5);
  const Outputs o = run_block("JacobianSubsystem", {{"robot", "arm4"}, {"geometric", true}}, {{"q", q}},
                              {{"J", {6, 4}}, {"Jpinv", {4, 6}}});
  rb::Kinematics kin(load_robot("arm4"));
  kin.update(q);
  Eigen::MatrixXd Jg(6, 4);
  kin.geometric_jacobian(Jg);
  EXPECT_LT((o.values[0] - Jg).norm(), 1e-14);
  // Column 1 by hand: the waist axis is base z through the origin: [z x p_e; z].
  const Eigen::Vector3d p = kin.pose().translation();
  EXPECT_NEAR(o.values[0](0, 0), -p.y(), 1e-14);
  EXPECT_NEAR(o.values[0](1, 0), p.x(), 1e-14);
  EXPECT_NEAR(o.values[0](5, 0), 1.0, 1e-14);
  EXPECT_LT((o.values[1] * o.values[0] - Eigen::Matrix4d::Identity()).norm(), 1e-12);  // rank 4
  EXPECT_LT((o.values[1] - Jg.completeOrthogonalDecomposition().pseudoInverse()).norm(), 1e-12);
}

TEST(JacobianSubsystem, UnusedInverseIsNotComputed) {
  // Constant q (3 nonzero) -> J (2x3, all nonzero here); Jpinv (3x2) unread: stays zero.
  const Eigen::Vector3d q(0.2, 0.5, 0.4);
  const Json d = one_block_diagram("JacobianSubsystem", {{"robot", "planar3"}, {"task", {"x", "y"}}}, {{"q", q}}, {"J"});
  blockrun::Simulator sim(compile_text(d));
  ASSERT_TRUE(sim.run().completed);
  int nonzero = 0;
  for (double v : const_cast<blockrun::Program&>(sim.program()).arena()) nonzero += v != 0;
  EXPECT_EQ(nonzero, 3 + 6) << "Jpinv was computed although nothing reads it";
}

TEST(NullSpaceSubsystem, JointLimitsGradientProjectedByHand) {
  // SCARA, task x, y, z: J is 3x4 with a zero fourth column, so the null space is the wrist.
  const Eigen::Vector4d q = kScaraQ;
  const Eigen::MatrixXd J = scara_hand_J(q).topRows(3);
  const Eigen::MatrixXd Jpinv = J.completeOrthogonalDecomposition().pseudoInverse();
  const double k0 = 7;
  const Outputs o = run_block("NullSpaceSubsystem", {{"robot", "scara"}, {"objective", "joint_limits"}, {"k0", k0}},
                              {{"q", q}, {"J", J}, {"Jpinv", Jpinv}}, {{"qdot0", {4, 1}}, {"w", {1, 1}}});
  // qbar = (0, -pi/8, 0.625, 0), range = (pi, 3pi/4, 0.75, 4pi), n = 4.
  const Eigen::Vector4d mid(0, -kPi / 8, 0.625, 0), range(kPi, 3 * kPi / 4, 0.75, 4 * kPi);
  const Eigen::Vector4d grad = -(q - mid).cwiseQuotient(range.cwiseProduct(range)) / 4;
  const double w = -(q - mid).cwiseQuotient(range).squaredNorm() / 8;
  const Eigen::Vector4d expected = (Eigen::Matrix4d::Identity() - Jpinv * J) * k0 * grad;
  EXPECT_LT((o.values[0] - expected).norm(), 1e-14) << o.values[0].transpose();
  EXPECT_NEAR(o.values[1](0, 0), w, 1e-15);
  // Only the wrist moves, towards the middle of its range, at k0 * grad_4.
  EXPECT_NEAR(o.values[0](3), k0 * grad(3), 1e-14);
  EXPECT_LT(o.values[0].col(0).head<3>().norm(), 1e-14);
  EXPECT_LT((J * o.values[0]).norm(), 1e-14);
}

TEST(NullSpaceSubsystem, ManipulabilityGradientMatchesCentralDifferences) {
  // A configuration far from the best of its self-motion (the projected gradient is not small).
  const Eigen::Vector3d q(0.9, 0.4, -1.6);
  const Eigen::MatrixXd J = planar3_hand_J(q);
  const Eigen::MatrixXd Jpinv = J.transpose() * (J * J.transpose()).inverse();
  const double k0 = 2;
  const Outputs o = run_block("NullSpaceSubsystem",
                              {{"robot", "planar3"}, {"objective", "manipulability"}, {"k0", k0}, {"task", {"x", "y"}}},
                              {{"q", q}, {"J", J}, {"Jpinv", Jpinv}}, {{"qdot0", {3, 1}}, {"w", {1, 1}}});
  auto manip = [](const Eigen::Vector3d& x) {
    const Eigen::MatrixXd Jx = planar3_hand_J(x);
    return std::sqrt((Jx * Jx.transpose()).determinant());
  };
  Eigen::Vector3d grad;
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d a = q, b = q;
    a(i) += h;
    b(i) -= h;
    grad(i) = (manip(a) - manip(b)) / (2 * h);
  }
  const Eigen::Vector3d expected = (Eigen::Matrix3d::Identity() - Jpinv * J) * k0 * grad;
  EXPECT_LT((o.values[0] - expected).norm(), 1e-8 * expected.norm()) << o.values[0].transpose();
  EXPECT_NEAR(o.values[1](0, 0), manip(q), 1e-14);
  EXPECT_LT((J * o.values[0]).norm(), 1e-13);
  EXPECT_GT(grad.dot(o.values[0].col(0)), 0);  // climbs w
}

TEST(NullSpaceSubsystem, ZeroGainGivesZero) {
  const Eigen::Vector4d q = kScaraQ;
  const Eigen::MatrixXd J = scara_hand_J(q).topRows(3);
  const Eigen::MatrixXd Jpinv = J.completeOrthogonalDecomposition().pseudoInverse();
  const Outputs o = run_block("NullSpaceSubsystem", {{"robot", "scara"}, {"k0", 0}},
                              {{"q", q}, {"J", J}, {"Jpinv", Jpinv}}, {{"qdot0", {4, 1}}});
  EXPECT_EQ(o.values[0], Eigen::MatrixXd::Zero(4, 1));
}

TEST(Manipulability, MatchesHandDeterminant) {
  const Eigen::Vector3d q(0.2, 0.5, 0.4);
  const Outputs o = run_block("Manipulability", {{"robot", "planar3"}, {"task", {"x", "y"}}}, {{"q", q}}, {{"w", {1, 1}}});
  const Eigen::MatrixXd J = planar3_hand_J(q);
  EXPECT_NEAR(o.values[0](0, 0), std::sqrt((J * J.transpose()).determinant()), 1e-14);
  // By hand at q = (0, pi/2, 0): link 1 along x, links 2 and 3 along y, so the 2x3 J is [[-1.4, -1.4, -0.6], [1, 0, 0]]: J J^T = [[4.28, -1.4], [-1.4, 1]], det = 2.32.
  const Outputs o2 = run_block("Manipulability", {{"robot", "planar3"}, {"task", {"x", "y"}}},
                               {{"q", Eigen::Vector3d(0, kPi / 2, 0)}}, {{"w", {1, 1}}});
  EXPECT_NEAR(o2.values[0](0, 0), std::sqrt(2.32), 1e-14);
}

TEST(Manipulability, ZeroAtTheScaraSingularity) {
  const Outputs o = run_block("Manipulability", {{"robot", "scara"}}, {{"q", Eigen::Vector4d(0.3, 0, 0.5, 0)}},
                              {{"w", {1, 1}}});
  EXPECT_NEAR(o.values[0](0, 0), 0, 1e-7);  // sqrt of a rounded zero determinant
  const Outputs regular = run_block("Manipulability", {{"robot", "scara"}}, {{"q", Eigen::Vector4d(0.3, -1, 0.5, 0)}},
                                    {{"w", {1, 1}}});
  EXPECT_NEAR(regular.values[0](0, 0), 0.25 * std::abs(std::sin(-1.0)), 1e-14);  // a1 a2 |sin theta2|
}

// ---- refusals --------------------------------------------------------------------------------

TEST(RoboticsRefusals, QOfTheWrongSizeNamesTheJointCount) {
  const blockrun::Error e = compile_error(one_block_diagram("DirectKinematics", {{"robot", "scara"}},
                                                            {{"q", Eigen::Vector3d(0, 0, 0.5)}}, {"x"}));
  EXPECT_TRUE(contains(e.message(), "q is 3x1 but robot 'scara' has 4 joints")) << e.what();
  EXPECT_EQ(e.where().block, "dut");
  EXPECT_EQ(e.where().port, "q");
  EXPECT_EQ(e.kind(), blockrun::Error::Kind::Refused);
}

TEST(RoboticsRefusals, PhiOnANonPlanarArmSaysWhy) {
  const blockrun::Error e = compile_error(one_block_diagram("DirectKinematics", {{"robot", "arm4"}, {"task", {"x", "phi"}}},
                                                            {{"q", Eigen::Vector4d::Zero()}}, {"x"}));
  EXPECT_TRUE(contains(e.message(), "phi")) << e.what();
  EXPECT_TRUE(contains(e.message(), "parallel to the base z axis")) << e.what();
  EXPECT_TRUE(contains(e.message(), "joint 1 has alpha")) << e.what();
  EXPECT_EQ(e.where().parameter, "task");
  EXPECT_EQ(e.where().block, "dut");
}

TEST(RoboticsRefusals, PhiRefusedInEveryTaskBlock) {
  for (const char* type : {"JacobianSubsystem", "Manipulability"}) {
    const blockrun::Error e = compile_error(one_block_diagram(type, {{"robot", "arm4"}, {"task", {"x", "y", "phi"}}},
                                                              {{"q", Eigen::Vector4d::Zero()}}, {}));
    EXPECT_TRUE(contains(e.message(), "parallel to the base z axis")) << type << ": " << e.what();
  }
  const blockrun::Error e = compile_error(
      one_block_diagram("NullSpaceSubsystem", {{"robot", "arm4"}, {"objective", "manipulability"}, {"task", {"phi"}}},
                        {{"q", Eigen::Vector4d::Zero()}, {"J", Eigen::MatrixXd::Zero(1, 4)}, {"Jpinv", Eigen::MatrixXd::Zero(4, 1)}},
                        {}));
  EXPECT_TRUE(contains(e.message(), "parallel to the base z axis")) << e.what();
}

TEST(RoboticsRefusals, UnknownRobotSaysDidYouMean) {
  const blockrun::Error e = compile_error(one_block_diagram("DirectKinematics", {{"robot", "scarra"}},
                                                            {{"q", Eigen::Vector4d::Zero()}}, {"x"}));
  EXPECT_TRUE(contains(e.message(), "unknown robot 'scarra'")) << e.what();
  EXPECT_TRUE(contains(e.hint(), "scara")) << e.what();
}

TEST(RoboticsRefusals, UnknownTaskCoordinate) {
  const blockrun::Error e = compile_error(one_block_diagram("DirectKinematics", {{"robot", "scara"}, {"task", {"x", "psi"}}},
                                                            {{"q", Eigen::Vector4d::Zero()}}, {"x"}));
  EXPECT_TRUE(contains(e.message(), "psi")) << e.what();
  EXPECT_TRUE(contains(e.hint(), "phi")) << e.what();
  EXPECT_EQ(e.where().parameter, "task");
}

TEST(RoboticsRefusals, NullSpaceChecksJAgainstTheTask) {
  const Eigen::Vector4d q = kScaraQ;
  const blockrun::Error e = compile_error(one_block_diagram(
      "NullSpaceSubsystem", {{"robot", "scara"}, {"task", {"x", "y", "z"}}},
      {{"q", q}, {"J", Eigen::MatrixXd::Zero(4, 4)}, {"Jpinv", Eigen::MatrixXd::Zero(4, 4)}}, {"qdot0"}));
  EXPECT_TRUE(contains(e.message(), "J is 4x4")) << e.what();
  EXPECT_TRUE(contains(e.message(), "needs 3x4")) << e.what();
  EXPECT_EQ(e.where().port, "J");
  const blockrun::Error e2 = compile_error(one_block_diagram(
      "NullSpaceSubsystem", {{"robot", "scara"}},
      {{"q", q}, {"J", Eigen::MatrixXd::Zero(3, 4)}, {"Jpinv", Eigen::MatrixXd::Zero(3, 4)}}, {"qdot0"}));
  EXPECT_TRUE(contains(e2.message(), "Jpinv is 3x4 but J is 3x4, so its inverse is 4x3")) << e2.what();
  EXPECT_EQ(e2.where().port, "Jpinv");
}

TEST(RoboticsRefusals, NegativeK0AndNegativeDamping) {
  const Eigen::Vector4d q = kScaraQ;
  const blockrun::Error e = compile_error(one_block_diagram(
      "NullSpaceSubsystem", {{"robot", "scara"}, {"k0", -1}},
      {{"q", q}, {"J", Eigen::MatrixXd::Zero(3, 4)}, {"Jpinv", Eigen::MatrixXd::Zero(4, 3)}}, {"qdot0"}));
  EXPECT_TRUE(contains(e.message(), "k0")) << e.what();
  EXPECT_EQ(e.where().parameter, "k0");
  const blockrun::Error e2 =
      compile_error(one_block_diagram("JacobianSubsystem", {{"robot", "scara"}, {"damping", -0.1}}, {{"q", q}}, {"J"}));
  EXPECT_EQ(e2.where().parameter, "damping") << e2.what();
}

TEST(RoboticsRefusals, JointLimitsNeedFiniteLimits) {
  Json d = one_block_diagram("NullSpaceSubsystem", {{"robot", "free"}},
                             {{"q", Eigen::Vector2d(0, 0)}, {"J", Eigen::MatrixXd::Zero(2, 2)}, {"Jpinv", Eigen::MatrixXd::Zero(2, 2)}},
                             {"qdot0"});
  d["robots"]["free"] = {{"joints", {{{"type", "revolute"}, {"a", 1}}, {{"type", "revolute"}, {"a", 1}}}}};
  const blockrun::Error e = compile_error(d);
  EXPECT_TRUE(contains(e.message(), "finite limits")) << e.what();
  EXPECT_TRUE(contains(e.message(), "robot 'free', joint 1")) << e.what();
}

TEST(RoboticsRefusals, ABadRobotIsRefusedAtCompileNamingRobotJointField) {
  // The robot check runs on every robot the diagram defines, used or not.
  Json d = one_block_diagram("DirectKinematics", {{"robot", "scara"}}, {{"q", Eigen::Vector4d::Zero()}}, {"x"});
  d["robots"]["broken"] = {{"joints", {{{"type", "revolute"}, {"a", 1}}, {{"type", "revolute"}, {"lenght", 1}}}}};
  const blockrun::Error e = compile_error(d);
  EXPECT_TRUE(contains(e.where().field, "robot 'broken'")) << e.what();
  EXPECT_TRUE(contains(e.where().field, "joint 2")) << e.what();
  EXPECT_TRUE(contains(e.where().field, "lenght")) << e.what();
}

TEST(RobotModelCache, SameDefinitionIsParsedOnce) {
  blockrun::Definition ref{"robots", "robot", "scara", blockrun::Json::parse(R"({"joints": [{"type": "revolute", "a": 1}]})"), "inline", {}};
  EXPECT_EQ(blockrun::blocks::cached_robot(ref).get(), blockrun::blocks::cached_robot(ref).get());
  blockrun::Definition other = ref;
  other.value["joints"][0]["a"] = 2;
  EXPECT_NE(blockrun::blocks::cached_robot(ref).get(), blockrun::blocks::cached_robot(other).get());
  EXPECT_EQ(blockrun::blocks::cached_robot(other)->joints[0].a, 2);
}
