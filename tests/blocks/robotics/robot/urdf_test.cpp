// URDF robots (docs/diagram-format.md#51-urdf-robots) against Orocos KDL chains built by hand from the same joints, the way
// ROS's kdl_parser builds them (a segment per joint: Joint(origin.p, origin.M * axis, RotAxis |
// TransAxis | None), f_tip = the joint's origin, the child link's inertia in the child's frame:
// com = the inertial origin, rotational inertia R_in I R_in^T about it); the lecture's 4R arm as
// URDF against its DH file; the URDF refusals; the Z-Y-X Euler-angle rows of the task Jacobian.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <random>
#include <sstream>

#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"
#include "tests/support/support.hpp"

namespace blockrun::robot {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr int kConfigurations = 200;
using blockrun::test::kPi;

std::string source_path(const std::string& relative) { return std::string(BLOCKRUN_SOURCE_DIR) + "/" + relative; }

// One URDF joint and the inertial of its child link.
struct UJoint {
  std::string name, type, parent, child;
  Vector3d xyz = Vector3d::Zero(), rpy = Vector3d::Zero(), axis = Vector3d::UnitZ();
  double lower = -1, upper = 1;
  double mass = 0;  // the child's inertial; 0: none
  Vector3d com = Vector3d::Zero(), com_rpy = Vector3d::Zero();
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;
};

std::string text3(const Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}

std::string urdf_text(const std::string& root, const std::vector<UJoint>& joints) {
  std::ostringstream out;
  out.precision(17);
  out << "<?xml version=\"1.0\"?>\n<robot name=\"test\">\n  <link name=\"" << root << "\"/>\n";
  for (const UJoint& j : joints) {
    out << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
        << "    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child << "\"/>\n"
        << "    <origin xyz=\"" << text3(j.xyz) << "\" rpy=\"" << text3(j.rpy) << "\"/>\n";
    if (j.type != "fixed") out << "    <axis xyz=\"" << text3(j.axis) << "\"/>\n";
    if (j.type == "revolute" || j.type == "prismatic")
      out << "    <limit lower=\"" << j.lower << "\" upper=\"" << j.upper << "\" effort=\"10\" velocity=\"1\"/>\n";
    out << "  </joint>\n  <link name=\"" << j.child << "\">\n";
    if (j.mass > 0)
      out << "    <inertial>\n      <origin xyz=\"" << text3(j.com) << "\" rpy=\"" << text3(j.com_rpy) << "\"/>\n"
          << "      <mass value=\"" << j.mass << "\"/>\n      <inertia ixx=\"" << j.ixx << "\" ixy=\"" << j.ixy
          << "\" ixz=\"" << j.ixz << "\" iyy=\"" << j.iyy << "\" iyz=\"" << j.iyz << "\" izz=\"" << j.izz
          << "\"/>\n    </inertial>\n";
    out << "  </link>\n";
  }
  out << "</robot>\n";
  return out.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  // ctest runs each test in its own process, several at once: the file name carries the process
  // id so that two tests writing "bad" never share a file.
  const auto path = std::filesystem::temp_directory_path() /
                    ("blockrun_urdf_test_" + std::to_string(::getpid()) + "_" + name + ".urdf");
  std::ofstream(path) << text;
  return path.string();
}

KDL::Frame kdl_origin(const Vector3d& xyz, const Vector3d& rpy) {
  return KDL::Frame(KDL::Rotation::RPY(rpy.x(), rpy.y(), rpy.z()), KDL::Vector(xyz.x(), xyz.y(), xyz.z()));
}

// The chain of `path` (joints base to tip), as kdl_parser builds it.
KDL::Chain kdl_chain(const std::vector<UJoint>& path) {
  KDL::Chain chain;
  for (const UJoint& j : path) {
    const KDL::Frame origin = kdl_origin(j.xyz, j.rpy);
    const Vector3d a = j.axis.normalized();
    const KDL::Vector axis = origin.M * KDL::Vector(a.x(), a.y(), a.z());
    const KDL::Joint joint = j.type == "fixed"       ? KDL::Joint(j.name, KDL::Joint::None)
                             : j.type == "prismatic" ? KDL::Joint(j.name, origin.p, axis, KDL::Joint::TransAxis)
                                                     : KDL::Joint(j.name, origin.p, axis, KDL::Joint::RotAxis);
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (j.mass > 0) {
      const KDL::Frame in = kdl_origin(j.com, j.com_rpy);
      const KDL::RotationalInertia I(j.ixx, j.iyy, j.izz, j.ixy, j.ixz, j.iyz);
      const KDL::RotationalInertia Ic = (in.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I)).getRotationalInertia();
      inertia = KDL::RigidBodyInertia(j.mass, in.p, Ic);
    }
    chain.addSegment(KDL::Segment(j.child, joint, origin, inertia));
  }
  return chain;
}

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
    T.translation()(r) = f.p(r);
  }
  return T;
}

// Relative to max(1, |reference|): what "agree to 1e-12" means for torques of tens of N m.
double relative_difference(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

struct Worst {
  double pose = 0, jacobian = 0, rnea = 0;
};

// FK, geometric Jacobian and RNEA of `robot` against `chain` at random configurations.
Worst compare_with_kdl(const Robot& robot, const KDL::Chain& chain, unsigned seed) {
  const int n = robot.dof();
  EXPECT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  Kinematics kin(robot);
  Dynamics dyn(robot);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(robot.gravity.x(), robot.gravity.y(), robot.gravity.z()));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-2, 2);
  Worst worst;
  KDL::JntArray q(n), qd(n), qdd(n), tau(n);
  KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
  for (int c = 0; c < kConfigurations; ++c) {
    for (int i = 0; i < n; ++i) {
      q(i) = robot.joints[i].type == JointType::Prismatic ? 0.3 * angle(rng) : angle(rng);
      qd(i) = rate(rng);
      qdd(i) = rate(rng);
    }
    kin.update(q.data);
    KDL::Frame pose;
    fk.JntToCart(q, pose);
    worst.pose = std::max(worst.pose, relative_difference(kin.pose().matrix(), to_eigen(pose).matrix()));
    MatrixXd J(6, n);
    kin.geometric_jacobian(J);
    KDL::Jacobian Jk(n);
    jac.JntToJac(q, Jk);
    worst.jacobian = std::max(worst.jacobian, relative_difference(J, Jk.data));
    VectorXd ours(n);
    dyn.inverse_dynamics(q.data, qd.data, qdd.data, ours);
    EXPECT_GE(rne.CartToJnt(q, qd, qdd, no_wrench, tau), 0);
    worst.rnea = std::max(worst.rnea, relative_difference(ours, tau.data));
  }
  return worst;
}

void expect_agreement(const Worst& worst) {
  EXPECT_LE(worst.pose, 1e-12);
  EXPECT_LE(worst.jacobian, 1e-12);
  EXPECT_LE(worst.rnea, 1e-12);
  std::printf("worst relative difference: pose %.2e, Jacobian %.2e, RNEA %.2e\n", worst.pose, worst.jacobian, worst.rnea);
}

// ---------------------------------------------------------------------------------------------
// The UR5 of diagrams/robots/ur5.urdf against a KDL chain of standard DH segments (Frame::DH)
// from Universal Robots' published table: a different construction of the same arm.

struct DhRow {
  double d, a, alpha, mass;
  Vector3d com;
  double radius, length;
  int axis;  // the cylinder's axis in DH frame i
};

Eigen::Matrix3d cylinder(double m, double r, double L, int axis) {
  const double ia = m * r * r / 2, it = m * (3 * r * r + L * L) / 12;
  Eigen::Matrix3d I = Eigen::Vector3d::Constant(it).asDiagonal();
  I(axis, axis) = ia;
  return I;
}

const std::vector<DhRow> kUr5 = {
    {0.089159, 0, kPi / 2, 3.7, {0, -0.02561, 0.00193}, 0.06, 0.15, 1},
    {0, -0.425, 0, 8.393, {0.2125, 0, 0.11336}, 0.06, 0.425, 0},
    {0, -0.39225, 0, 2.275, {0.15, 0, 0.0265}, 0.06, 0.39225, 0},
    {0.10915, 0, kPi / 2, 1.219, {0, -0.0018, 0.01634}, 0.06, 0.12, 1},
    {0.09465, 0, -kPi / 2, 1.219, {0, 0.0018, 0.01634}, 0.06, 0.12, 1},
    {0.0823, 0, 0, 0.1879, {0, 0, -0.001159}, 0.0375, 0.0345, 2},
};

KDL::Chain ur5_dh_chain() {
  KDL::Chain chain;
  for (const DhRow& row : kUr5) {
    const Eigen::Matrix3d I = cylinder(row.mass, row.radius, row.length, row.axis);
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(row.a, row.alpha, row.d, 0),
                                  KDL::RigidBodyInertia(row.mass, KDL::Vector(row.com.x(), row.com.y(), row.com.z()),
                                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), 0, 0, 0))));
  }
  return chain;
}

TEST(Urdf, Ur5AgreesWithKdlDhChain) {
  const Robot ur5 = robot_from_file(source_path("diagrams/robots/ur5.urdf"), "");
  EXPECT_EQ(ur5.name, "ur5");
  ASSERT_EQ(ur5.dof(), 6);
  EXPECT_EQ(ur5.joints[0].name, "shoulder_pan_joint");
  EXPECT_EQ(ur5.joints[5].name, "wrist_3_joint");
  EXPECT_DOUBLE_EQ(ur5.joints[2].q_max, 2 * kPi);
  expect_agreement(compare_with_kdl(ur5, ur5_dh_chain(), 1));
  // The published home pose, q = 0: the tool at [a2 + a3, -(d4 + d6), d1 - d5]... in UR's DH
  // frames: x = a2 + a3 = -0.81725, y = -(d4 + d6) = -0.19145, z = d1 - d5 = -0.005491.
  Kinematics kin(ur5);
  kin.update(VectorXd::Zero(6));
  EXPECT_NEAR(kin.pose().translation().x(), -0.81725, 1e-12);
  EXPECT_NEAR(kin.pose().translation().y(), -0.19145, 1e-12);
  EXPECT_NEAR(kin.pose().translation().z(), 0.089159 - 0.09465, 1e-12);
}

// A chain with prismatic, continuous and fixed joints (a fixed joint before the first moving one,
// one between moving joints carrying a link with mass, one to the tip carrying mass), unnormalised
// axes, rotated origins and rotated inertial frames.
std::vector<UJoint> mixed_chain() {
  std::vector<UJoint> j(6);
  j[0] = {"mount", "fixed", "world", "base", {0.1, -0.2, 0.3}, {0.2, -0.1, 0.4}};
  j[0].mass = 2;  // fixed to the world: no effect on the joints
  j[0].ixx = j[0].iyy = j[0].izz = 0.1;
  j[1] = {"j1", "revolute", "base", "l1", {0, 0, 0.2}, {0, 0, 0.3}, {1, 1, 0}, -3, 3};
  j[1].mass = 3, j[1].com = {0.1, 0.02, -0.05}, j[1].com_rpy = {0.3, -0.2, 0.5};
  j[1].ixx = 0.02, j[1].ixy = 0.001, j[1].ixz = -0.002, j[1].iyy = 0.03, j[1].iyz = 0.0005, j[1].izz = 0.025;
  j[2] = {"bracket", "fixed", "l1", "l1b", {0.3, 0.05, 0}, {-0.4, 0.2, 0.1}};
  j[2].mass = 1.5, j[2].com = {0.02, 0, 0.01}, j[2].com_rpy = {0.1, 0.2, 0.3};
  j[2].ixx = 0.004, j[2].iyy = 0.005, j[2].izz = 0.006, j[2].ixy = 0.0002;
  j[3] = {"slide", "prismatic", "l1b", "l2", {0.1, 0, 0.05}, {0.5, 0.1, -0.3}, {0, 2, 1}, -0.5, 0.5};
  j[3].mass = 2, j[3].com = {0, 0.1, 0.03}, j[3].com_rpy = {-0.2, 0, 0.7};
  j[3].ixx = 0.01, j[3].iyy = 0.012, j[3].izz = 0.008, j[3].iyz = -0.001;
  j[4] = {"spin", "continuous", "l2", "l3", {0.2, -0.1, 0.1}, {0.1, 0.6, -0.2}, {0.3, -0.2, 0.9}};
  j[4].mass = 1, j[4].com = {0.05, 0.05, 0}, j[4].com_rpy = {0, 0.4, 0};
  j[4].ixx = 0.003, j[4].iyy = 0.002, j[4].izz = 0.004, j[4].ixz = 0.0003;
  j[5] = {"flange", "fixed", "l3", "ee", {0.0, 0.05, 0.12}, {0.3, 0.2, 0.1}};
  j[5].mass = 0.5, j[5].com = {0, 0, 0.02}, j[5].ixx = j[5].iyy = 0.0004, j[5].izz = 0.0002;
  return j;
}

TEST(Urdf, MixedChainAgreesWithKdl) {
  const std::vector<UJoint> joints = mixed_chain();
  const Robot robot = robot_from_urdf(write_temp("mixed", urdf_text("world", joints)), "mixed");
  ASSERT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.joints[1].type, JointType::Prismatic);
  EXPECT_NEAR(robot.joints[0].axis.norm(), 1, 1e-15);
  EXPECT_FALSE(robot.joints[2].has_limits);  // continuous: no limits
  EXPECT_TRUE(std::isinf(robot.joints[2].q_max));
  // Dynamics: the bracket's mass folds into l1, the flange's into l3.
  EXPECT_DOUBLE_EQ(robot.joints[0].mass, 4.5);
  EXPECT_DOUBLE_EQ(robot.joints[2].mass, 1.5);
  expect_agreement(compare_with_kdl(robot, kdl_chain(joints), 2));
}

// A tree: base_link -> a -> (b -> c -> tip_c, d -> e): the chain to tip_c is chosen by tip_link.
std::vector<UJoint> tree() {
  std::vector<UJoint> j(6);
  j[0] = {"ja", "revolute", "base_link", "a", {0, 0, 0.1}, {0, 0, 0}, {0, 0, 1}, -3, 3};
  j[0].mass = 2, j[0].com = {0, 0, 0.05}, j[0].ixx = j[0].iyy = 0.01, j[0].izz = 0.005;
  j[1] = {"jb", "revolute", "a", "b", {0, 0.1, 0.2}, {kPi / 2, 0, 0}, {0, 0, 1}, -2, 2};
  j[1].mass = 1.5, j[1].com = {0.15, 0, 0}, j[1].com_rpy = {0, 0.3, 0};
  j[1].ixx = 0.002, j[1].iyy = j[1].izz = 0.01;
  j[2] = {"jc", "revolute", "b", "c", {0.3, 0, 0}, {0, 0, 0.2}, {0, 0, -1}, -2, 2};
  j[2].mass = 1, j[2].com = {0.1, 0.01, 0}, j[2].ixx = 0.001, j[2].iyy = j[2].izz = 0.005;
  j[3] = {"jtip", "fixed", "c", "tip_c", {0.2, 0, 0}, {0, kPi / 2, 0}};
  j[4] = {"jd", "revolute", "a", "d", {0, -0.1, 0.2}, {-kPi / 2, 0, 0}, {0, 0, 1}, -2, 2};
  j[4].mass = 1, j[4].ixx = j[4].iyy = j[4].izz = 0.001;
  j[5] = {"je", "prismatic", "d", "e", {0.1, 0, 0}, {0, 0, 0}, {1, 0, 0}, 0, 0.2};
  return j;
}

TEST(Urdf, BranchingTreeWithTipAgreesWithKdl) {
  const std::vector<UJoint> joints = tree();
  const std::string path = write_temp("tree", urdf_text("base_link", joints));
  const Robot robot = robot_from_urdf(path, "tree", "", "tip_c");
  ASSERT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.joints[2].name, "jc");
  expect_agreement(compare_with_kdl(robot, kdl_chain({joints[0], joints[1], joints[2], joints[3]}), 3));
  // From an inner base_link: the chain a -> tip_c, two joints.
  const Robot inner = robot_from_urdf(path, "tree", "a", "tip_c");
  EXPECT_EQ(inner.dof(), 2);
  expect_agreement(compare_with_kdl(inner, kdl_chain({joints[1], joints[2], joints[3]}), 4));
}

// ---------------------------------------------------------------------------------------------
// The lecture's 4R arm: its URDF file and its DH file are the same robot.

TEST(Urdf, Arm4UrdfEqualsDh) {
  const Robot dh = robot_from_file(source_path("diagrams/robots/arm4.json"), "");
  const Robot urdf = robot_from_file(source_path("diagrams/robots/arm4.urdf"), "");
  ASSERT_EQ(urdf.dof(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(urdf.joints[i].q_min, dh.joints[i].q_min);
    EXPECT_DOUBLE_EQ(urdf.joints[i].q_max, dh.joints[i].q_max);
  }
  Kinematics kd(dh), ku(urdf);
  Dynamics dd(dh), du(urdf);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  double pose = 0, jacobian = 0, inertia = 0, effects = 0;
  for (int c = 0; c < kConfigurations; ++c) {
    VectorXd q(4), qd(4);
    for (int i = 0; i < 4; ++i) q(i) = angle(rng), qd(i) = angle(rng);
    kd.update(q);
    ku.update(q);
    pose = std::max(pose, relative_difference(ku.pose().matrix(), kd.pose().matrix()));
    MatrixXd Jd(6, 4), Ju(6, 4), Bd(4, 4), Bu(4, 4);
    kd.geometric_jacobian(Jd);
    ku.geometric_jacobian(Ju);
    jacobian = std::max(jacobian, relative_difference(Ju, Jd));
    dd.inertia_matrix(q, Bd);
    du.inertia_matrix(q, Bu);
    inertia = std::max(inertia, relative_difference(Bu, Bd));
    VectorXd hd(4), hu(4);
    dd.nonlinear_effects(q, qd, hd);
    du.nonlinear_effects(q, qd, hu);
    effects = std::max(effects, relative_difference(hu, hd));
  }
  EXPECT_LE(pose, 1e-12);
  EXPECT_LE(jacobian, 1e-12);
  EXPECT_LE(inertia, 1e-12);
  EXPECT_LE(effects, 1e-12);
  std::printf("arm4 URDF vs DH, worst relative difference: pose %.2e, J %.2e, B %.2e, h %.2e\n", pose, jacobian,
              inertia, effects);
}

// ---------------------------------------------------------------------------------------------
// Refusals: each names the file, the joint or link, and the line where it is written.

Error urdf_refusal(const std::string& text, const std::string& base = "", const std::string& tip = "") {
  const std::string path = write_temp("bad", text);
  try {
    robot_from_urdf(path, "bad", base, tip);
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    return e;
  }
  ADD_FAILURE() << "not refused:\n" << text;
  return Error("");
}

const char* kHeader = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n  <link name=\"l1\"/>\n";

std::string one_joint(const std::string& type, const std::string& extra = "") {
  return std::string(kHeader) + "  <joint name=\"j1\" type=\"" + type +
         "\">\n    <parent link=\"base\"/>\n    <child link=\"l1\"/>\n    <axis xyz=\"0 0 1\"/>\n" + extra +
         "  </joint>\n</robot>\n";
}

TEST(UrdfRefusals, MalformedXmlNamesTheLine) {
  const Error e = urdf_refusal(std::string(kHeader) + "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\">\n</robot>\n");
  EXPECT_NE(e.message().find("not well-formed XML"), std::string::npos) << e.what();
  EXPECT_GE(e.where().line, 5) << e.what();
}

TEST(UrdfRefusals, UrdfdomErrorNamesTheJointAndItsLine) {
  // A revolute joint without <limit>: urdfdom refuses it, naming the joint, and we add its line.
  const Error e = urdf_refusal(one_joint("revolute"));
  EXPECT_NE(e.message().find("urdfdom"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().line, 5) << e.what();
  EXPECT_NE(e.where().field.find("joint 'j1'"), std::string::npos) << e.what();
}

TEST(UrdfRefusals, FloatingPlanarAndMimicJoints) {
  for (const std::string type : {"floating", "planar"}) {
    const Error e = urdf_refusal(one_joint(type));
    EXPECT_NE(e.message().find(type), std::string::npos) << e.what();
    EXPECT_NE(e.where().field.find("joint 'j1'"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 5) << e.what();
  }
  const std::string mimic = std::string(kHeader) +
                            "  <link name=\"l2\"/>\n"
                            "  <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/></joint>\n"
                            "  <joint name=\"finger\" type=\"continuous\"><parent link=\"l1\"/><child link=\"l2\"/>\n"
                            "    <mimic joint=\"j1\" multiplier=\"2\"/></joint>\n</robot>\n";
  const Error e = urdf_refusal(mimic);
  EXPECT_NE(e.message().find("mimic"), std::string::npos) << e.what();
  EXPECT_NE(e.where().field.find("joint 'finger'"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().line, 7) << e.what();
}

TEST(UrdfRefusals, BranchingTreeNeedsTipLink) {
  const Error e = urdf_refusal(urdf_text("base_link", tree()));
  EXPECT_NE(e.message().find("branches at link 'a'"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("tip_c"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("e"), std::string::npos) << e.what();
}

TEST(UrdfRefusals, UnknownLinkWithTheNearName) {
  const Error e = urdf_refusal(urdf_text("base_link", tree()), "", "tip_d");
  EXPECT_NE(e.message().find("unknown link 'tip_d'"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("tip_c"), std::string::npos) << e.what();
  EXPECT_NE(e.where().field.find("tip_link"), std::string::npos) << e.what();
  const Error b = urdf_refusal(urdf_text("base_link", tree()), "bse_link", "tip_c");
  EXPECT_NE(b.hint().find("base_link"), std::string::npos) << b.what();
}

TEST(UrdfRefusals, ALinkTheDefinitionNamesIsRefusedWhereTheDefinitionWritesIt) {
  const std::string path = write_temp("tree", urdf_text("base_link", tree()));
  const std::map<std::string, Where> written = {{"urdf", Where::in_file("diagram.json", 9, 15)},
                                                {"tip_link", Where::in_file("diagram.json", 11, 19)},
                                                {"base_link", Where::in_file("diagram.json", 10, 20)}};
  const auto refusal = [&](const std::string& file, const std::string& base, const std::string& tip) {
    try {
      robot_from_urdf(file, "arm", base, tip, Eigen::Vector3d(0, 0, -9.81), written);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "not refused";
    return Error("");
  };
  const Error tip = refusal(path, "", "tip_d");
  EXPECT_EQ(tip.where().file, "diagram.json") << tip.what();
  EXPECT_EQ(tip.where().line, 11) << tip.what();
  EXPECT_EQ(tip.where().field, "robot 'arm', field 'tip_link'") << tip.what();
  EXPECT_NE(tip.message().find("unknown link 'tip_d': the URDF file " + path + " has the links base_link, a, "),
            std::string::npos)
      << tip.what();
  EXPECT_EQ(tip.hint(), "did you mean 'tip_c'?");
  const Error base = refusal(path, "bse_link", "tip_c");
  EXPECT_EQ(base.where().line, 10) << base.what();
  EXPECT_EQ(base.where().field, "robot 'arm', field 'base_link'") << base.what();
  const Error below = refusal(path, "d", "tip_c");  // tip_c is on another branch
  EXPECT_EQ(below.where().line, 11) << below.what();
  EXPECT_NE(below.message().find("not below base_link 'd'"), std::string::npos) << below.what();
  const Error missing = refusal(path + ".missing", "", "");
  EXPECT_EQ(missing.where().line, 9) << missing.what();
  EXPECT_NE(missing.message().find("cannot open the URDF file '" + path + ".missing'"), std::string::npos)
      << missing.what();
  // What is wrong in the file itself stays at the file's line.
  const Error branching = refusal(path, "", "");
  EXPECT_EQ(branching.where().file, path) << branching.what();
  EXPECT_GT(branching.where().line, 0) << branching.what();
}

TEST(UrdfRefusals, ChainWithoutMovingJoint) {
  const Error e = urdf_refusal(urdf_text("base_link", tree()), "c", "tip_c");
  EXPECT_NE(e.message().find("no moving joint"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("jtip"), std::string::npos) << e.what();
  EXPECT_NE(e.where().field.find("joint 'jtip'"), std::string::npos) << e.what();
  EXPECT_GT(e.where().line, 0) << e.what();
}

TEST(UrdfRefusals, TipNotBelowBase) {
  const Error e = urdf_refusal(urdf_text("base_link", tree()), "d", "tip_c");
  EXPECT_NE(e.message().find("not below base_link 'd'"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------------
// Z-Y-X Euler angles: the task's analytic rows against central differences of the angles.

Eigen::Vector3d wrap_difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3d d = a - b;
  for (int i = 0; i < 3; ++i) d(i) = std::remainder(d(i), 2 * kPi);
  return d;
}

TEST(EulerAngles, AnglesRebuildThePose) {
  const Robot ur5 = robot_from_file(source_path("diagrams/robots/ur5.urdf"), "");
  Kinematics kin(ur5, task_from_names({"roll", "pitch", "yaw"}));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int c = 0; c < kConfigurations; ++c) {
    VectorXd q(6);
    for (int i = 0; i < 6; ++i) q(i) = angle(rng);
    kin.update(q);
    VectorXd x(3);
    kin.task(x);
    EXPECT_LE(std::abs(x(1)), kPi / 2);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(x(2), Vector3d::UnitZ()) * Eigen::AngleAxisd(x(1), Vector3d::UnitY()) *
                               Eigen::AngleAxisd(x(0), Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_LE((R - kin.pose().linear()).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(EulerAngles, JacobianRowsMatchCentralDifferences) {
  const Robot ur5 = robot_from_file(source_path("diagrams/robots/ur5.urdf"), "");
  Kinematics kin(ur5, task_from_names({"x", "roll", "pitch", "yaw", "z"}));
  Kinematics probe(ur5, task_from_names({"x", "roll", "pitch", "yaw", "z"}));
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const double h = 1e-6;
  double worst = 0, worst_derivative = 0;
  int tested = 0;
  while (tested < kConfigurations) {
    VectorXd q(6);
    for (int i = 0; i < 6; ++i) q(i) = angle(rng);
    kin.update(q);
    VectorXd x(5);
    kin.task(x);
    if (std::abs(std::cos(x(2))) < 0.05) continue;  // near pitch = +-pi/2 the rows blow up
    ++tested;
    MatrixXd J(5, 6), numeric(5, 6);
    kin.jacobian(J);
    for (int k = 0; k < 6; ++k) {
      VectorXd plus = q, minus = q, xp(5), xm(5);
      plus(k) += h;
      minus(k) -= h;
      probe.update(plus);
      probe.task(xp);
      probe.update(minus);
      probe.task(xm);
      numeric.col(k) = (xp - xm) / (2 * h);
      numeric.col(k).segment<3>(1) = wrap_difference(xp.segment<3>(1), xm.segment<3>(1)) / (2 * h);
      // dJ/dq_k (used by the manipulability gradient) against differences of J.
      MatrixXd Jp(5, 6), Jm(5, 6), dJ(5, 6);
      probe.update(plus);
      probe.jacobian(Jp);
      probe.update(minus);
      probe.jacobian(Jm);
      kin.jacobian_derivative(k, dJ);
      worst_derivative = std::max(worst_derivative, ((Jp - Jm) / (2 * h) - dJ).cwiseAbs().maxCoeff() /
                                                         std::max(1.0, dJ.cwiseAbs().maxCoeff()));
    }
    worst = std::max(worst, (J - numeric).cwiseAbs().maxCoeff() / std::max(1.0, J.cwiseAbs().maxCoeff()));
  }
  EXPECT_LE(worst, 1e-8);
  EXPECT_LE(worst_derivative, 1e-6);
  std::printf("Euler rows vs central differences: worst %.2e (J), %.2e (dJ/dq)\n", worst, worst_derivative);
}

TEST(EulerAngles, SingularityIsDetected) {
  // One joint about y: pitch = q; at q = pi/2 the angles are singular.
  const std::string text = std::string(kHeader) +
                           "  <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/>"
                           "<axis xyz=\"0 1 0\"/></joint>\n</robot>\n";
  const Robot robot = robot_from_urdf(write_temp("pitch", text), "pitch");
  Kinematics kin(robot, task_from_names({"roll", "pitch", "yaw"}));
  kin.update(VectorXd::Constant(1, 0.3));
  EXPECT_FALSE(kin.at_euler_singularity());
  VectorXd x(3);
  kin.task(x);
  EXPECT_NEAR(x(1), 0.3, 1e-15);
  kin.update(VectorXd::Constant(1, kPi / 2));
  EXPECT_TRUE(kin.at_euler_singularity());
}

}  // namespace
}  // namespace blockrun::robot
