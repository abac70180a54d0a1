// PoseError and PoseFromVector (docs/diagram-format.md#52-orientation) against hand values and Eigen's quaternion algebra, and
// every robotics block on a URDF robot: the lecture's 4R arm as URDF gives what its DH file gives.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "robotics_test_support.hpp"
#include "tests/support/support.hpp"

using namespace robotics_test;
using blockrun::Size;

namespace {

using blockrun::test::kPi;

Eigen::Matrix4d homogeneous(const Eigen::Quaterniond& q, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  T.block<3, 1>(0, 3) = p;
  return T;
}

Eigen::VectorXd pose_vector(const Eigen::Quaterniond& q, const Eigen::Vector3d& p) {
  Eigen::VectorXd v(7);
  v << p, q.w(), q.x(), q.y(), q.z();
  return v;
}

Eigen::VectorXd pose_error(const Eigen::MatrixXd& Td, const Eigen::MatrixXd& T) {
  return run_block("PoseError", Json::object(), {{"Td", Td}, {"T", T}}, {{"e", Size{6, 1}}}).values[0];
}

TEST(PoseError, HandValues) {
  // Td: identity orientation at [1, 2, 3]; T: turned by a about z at [0.5, 2, 3].
  // e = [0.5, 0, 0, 0, 0, -sin(a/2)].
  const double a = 0.7;
  const Eigen::Quaterniond qz(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
  const Eigen::VectorXd e = pose_error(pose_vector(Eigen::Quaterniond::Identity(), {1, 2, 3}),
                                       homogeneous(qz, {0.5, 2, 3}));
  Eigen::VectorXd want(6);
  want << 0.5, 0, 0, 0, 0, -std::sin(a / 2);
  EXPECT_LE((e - want).cwiseAbs().maxCoeff(), 1e-15) << e.transpose();
}

TEST(PoseError, IsTheVectorPartOfQdTimesQInverse) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (int c = 0; c < 20; ++c) {
    const Eigen::Quaterniond qd(g(rng), g(rng), g(rng), g(rng)), q(g(rng), g(rng), g(rng), g(rng));
    const Eigen::Vector3d pd(g(rng), g(rng), g(rng)), p(g(rng), g(rng), g(rng));
    // Each taken with eta >= 0, as the format says: an unnormalised 7x1 with any sign is the same.
    Eigen::Quaterniond ud = qd.normalized(), u = q.normalized();
    if (ud.w() < 0) ud.coeffs() *= -1;
    if (u.w() < 0) u.coeffs() *= -1;
    Eigen::VectorXd want(6);
    want << pd - p, (ud * u.conjugate()).vec();
    const Eigen::VectorXd scaled = pose_vector(Eigen::Quaterniond(-3 * qd.coeffs()), pd);
    EXPECT_LE((pose_error(scaled, homogeneous(q, p)) - want).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((pose_error(homogeneous(qd, pd), pose_vector(q, p)) - want).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(PoseError, RefusesAPoseOfTheWrongSize) {
  Json d = one_block_diagram("PoseError", Json::object(), {{"Td", Eigen::MatrixXd::Zero(6, 1)}, {"T", Eigen::Matrix4d::Identity()}}, {"e"});
  const blockrun::Error e = compile_error(d);
  EXPECT_TRUE(contains(e.what(), "Td is 6x1, not a pose")) << e.what();
  EXPECT_TRUE(contains(e.what(), "7x1")) << e.what();
}

TEST(PoseFromVector, QuaternionAndRpy) {
  const Eigen::Quaterniond q(0.3, -0.5, 0.2, 0.8);
  Eigen::VectorXd v = pose_vector(q, {1, -2, 0.5});
  v.segment<4>(3) *= 2.5;  // normalised by the block
  const Eigen::MatrixXd T = run_block("PoseFromVector", Json::object(), {{"in", v}}, {{"T", Size{4, 4}}}).values[0];
  EXPECT_LE((T - homogeneous(q, {1, -2, 0.5})).cwiseAbs().maxCoeff(), 1e-15);

  Eigen::VectorXd r(6);
  r << 0.1, 0.2, 0.3, 0.4, -0.5, 2.0;  // roll, pitch, yaw
  const Eigen::MatrixXd Tr =
      run_block("PoseFromVector", {{"orientation", "rpy"}}, {{"in", r}}, {{"T", Size{4, 4}}}).values[0];
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LE((Tr.topLeftCorner<3, 3>() - Rz * Ry * Rx).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(Tr(0, 3), 0.1);
  EXPECT_EQ(Tr(3, 3), 1.0);
}

TEST(PoseFromVector, RefusesTheWrongWidth) {
  const blockrun::Error e = compile_error(
      one_block_diagram("PoseFromVector", {{"orientation", "rpy"}}, {{"in", Eigen::MatrixXd::Zero(7, 1)}}, {"T"}));
  EXPECT_TRUE(contains(e.what(), "orientation 'rpy' takes 6x1")) << e.what();
}

// Every robotics block on the 4R arm's URDF file gives what it gives on the DH file.
TEST(UrdfRobotBlocks, Arm4UrdfGivesTheDhResults) {
  Eigen::VectorXd q(4), qd(4), qdd(4);
  q << 0.3, -0.7, 1.1, 0.4;
  qd << 0.5, -0.2, 0.3, 1.0;
  qdd << -0.4, 0.6, 0.2, -1.0;
  struct Probe {
    std::string type;
    Json params;
    std::vector<Input> inputs;
    std::vector<std::pair<std::string, Size>> outputs;
  };
  Eigen::MatrixXd J(3, 4), Jpinv(4, 3);
  {
    const auto o = run_block("JacobianSubsystem", {{"robot", "arm4"}}, {{"q", q}}, {{"J", Size{3, 4}}, {"Jpinv", Size{4, 3}}});
    J = o.values[0];
    Jpinv = o.values[1];
  }
  const std::vector<Probe> probes = {
      {"DirectKinematics", {{"task", {"x", "y", "z", "roll", "pitch", "yaw"}}}, {{"q", q}}, {{"x", Size{6, 1}}, {"T", Size{4, 4}}}},
      {"JacobianSubsystem", {{"geometric", true}}, {{"q", q}}, {{"J", Size{6, 4}}, {"Jpinv", Size{4, 6}}}},
      {"JacobianSubsystem", {{"task", {"x", "z", "pitch"}}}, {{"q", q}}, {{"J", Size{3, 4}}}},
      {"Manipulability", Json::object(), {{"q", q}}, {{"w", Size{1, 1}}}},
      {"NullSpaceSubsystem", {{"objective", "manipulability"}, {"k0", 2}}, {{"q", q}, {"J", J}, {"Jpinv", Jpinv}},
       {{"qdot0", Size{4, 1}}, {"w", Size{1, 1}}}},
      {"NullSpaceSubsystem", {{"objective", "joint_limits"}, {"k0", 2}}, {{"q", q}, {"J", J}, {"Jpinv", Jpinv}},
       {{"qdot0", Size{4, 1}}}},
      {"ManipulatorDynamics", Json::object(), {{"q", q}, {"qd", qd}}, {{"B", Size{4, 4}}, {"h", Size{4, 1}}}},
      {"InverseDynamics", Json::object(), {{"q", q}, {"qd", qd}, {"qdd", qdd}}, {{"tau", Size{4, 1}}}},
      {"ForwardDynamics", Json::object(), {{"q", q}, {"qd", qd}, {"tau", qdd}}, {{"qdd", Size{4, 1}}}},
  };
  for (const Probe& p : probes) {
    Json dh = p.params, urdf = p.params;
    dh["robot"] = "arm4";
    urdf["robot"] = "arm4_urdf";
    const auto a = run_block(p.type, dh, p.inputs, p.outputs);
    const auto b = run_block(p.type, urdf, p.inputs, p.outputs);
    for (std::size_t i = 0; i < p.outputs.size(); ++i)
      EXPECT_LE((a.values[i] - b.values[i]).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, a.values[i].cwiseAbs().maxCoeff()))
          << p.type << " " << p.outputs[i].first << "\nDH:\n" << a.values[i] << "\nURDF:\n" << b.values[i];
  }
}

}  // namespace
