// Shared by the robot model tests: the robots, random configurations, numerical derivatives of
// forward kinematics and a KDL chain built independently from the same DH table.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <random>
#include <string>

#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot/robot.hpp"

namespace blockrun::robot::testing {

inline std::string robot_path(const std::string& name) {
  return std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/" + name + ".json";
}

inline Robot shipped_robot(const std::string& name) { return robot_from_file(robot_path(name), name); }

inline Robot robot_from_text(const std::string& text, const std::string& name = "r") {
  return robot_from_json(nlohmann::ordered_json::parse(text), name, "test.json");
}

// Craig's modified DH, with everything that can go wrong: offsets, scales (including a reversed,
// doubled prismatic joint), a fixed theta on the prismatic joint, a rotated base and a tool.
inline Robot modified_dh_arm() {
  return robot_from_text(R"({
    "convention": "modified",
    "base": { "translation": [0.1, -0.2, 0.5], "rpy": [0.1, 0.2, 0.3] },
    "tool": { "translation": [0.02, 0.0, 0.1], "rpy": [0.3, -0.2, 0.1] },
    "joints": [
      { "type": "revolute",  "a": 0,    "alpha": 0,       "d": 0.3,  "offset": 0.1 },
      { "type": "revolute",  "a": 0.1,  "alpha": "-pi/2", "d": 0.05, "scale": -1 },
      { "type": "prismatic", "a": 0.4,  "alpha": "pi/2",  "theta": 0.2, "scale": -2, "offset": 0.3,
        "limits": [0, 0.5] },
      { "type": "revolute",  "a": 0.05, "alpha": "-pi/2", "d": 0.2,  "scale": 0.5, "offset": -0.4 }
    ]
  })", "craig4");
}

// A standard-DH arm with every DH field non-zero, offsets, scales, a prismatic joint with a fixed
// theta, a rotated base and a tool.
inline Robot twisted_standard_arm() {
  return robot_from_text(R"({
    "base": { "translation": [0.3, 0.1, -0.2], "rpy": [-0.4, 0.25, 1.1] },
    "tool": { "translation": [0.05, -0.03, 0.12], "rpy": [0.2, 0.1, -0.3] },
    "joints": [
      { "type": "revolute",  "a": 0.2,  "alpha": 0.7,  "d": 0.3,  "offset": 0.2 },
      { "type": "prismatic", "a": 0.15, "alpha": -1.1, "theta": 0.4, "scale": -1, "offset": 0.1,
        "limits": [0, 0.6] },
      { "type": "revolute",  "a": 0.35, "alpha": 2.0,  "d": -0.1, "scale": 2 },
      { "type": "revolute",  "a": 0.1,  "alpha": "pi/2", "d": 0.08, "scale": -1, "offset": 0.5 },
      { "type": "revolute",  "a": 0.0,  "alpha": 0.3,  "d": 0.12 }
    ]
  })", "twisted5");
}

// A random configuration, inside finite limits, else in [-pi, pi].
inline Eigen::VectorXd random_configuration(const Robot& robot, std::mt19937& rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joints[i];
    const double lo = std::isfinite(j.q_min) ? j.q_min : -M_PI;
    const double hi = std::isfinite(j.q_max) ? j.q_max : M_PI;
    q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// omega from a skew-symmetric matrix W = omega^.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& W) {
  return Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
}

// The geometric Jacobian by central differences of forward kinematics: linear rows dp/dq_i,
// angular rows from omega^ = dR/dq_i R^T.
inline Eigen::MatrixXd numerical_geometric_jacobian(const Robot& robot, const Eigen::VectorXd& q,
                                                   double h = 1e-6) {
  const Eigen::Isometry3d T = forward_kinematics(robot, q);
  Eigen::MatrixXd J(6, robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const Eigen::Isometry3d Tp = forward_kinematics(robot, qp), Tm = forward_kinematics(robot, qm);
    J.col(i).head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::Matrix3d dR = (Tp.linear() - Tm.linear()) / (2 * h);
    J.col(i).tail<3>() = vee(dR * T.linear().transpose());
  }
  return J;
}

// The task Jacobian by central differences of the task vector.
inline Eigen::MatrixXd numerical_task_jacobian(Kinematics& kin, const Eigen::VectorXd& q, double h = 1e-6) {
  Eigen::MatrixXd J(kin.task_size(), kin.dof());
  Eigen::VectorXd xp(kin.task_size()), xm(kin.task_size());
  for (int i = 0; i < kin.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    kin.update(qp);
    kin.task(xp);
    kin.update(qm);
    kin.task(xm);
    J.col(i) = (xp - xm) / (2 * h);
  }
  kin.update(q);
  return J;
}

// ---------------------------------------------------------------------------------------------
// KDL, built from the DH table without the library's joint transforms.

inline KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

inline Eigen::Matrix4d from_kdl(const KDL::Frame& F) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = F.M(r, c);
    m(r, 3) = F.p(r);
  }
  return m;
}

// KDL's joint moves by scale*q + offset about (or along) its segment's z axis.
inline KDL::Joint kdl_joint(const Joint& joint) {
  return KDL::Joint(joint.type == JointType::Revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ, joint.scale,
                    joint.offset);
}

// The DH constants that are not the joint variable.
inline double fixed_theta(const Joint& j) { return j.type == JointType::Prismatic ? j.theta : 0.0; }
inline double fixed_d(const Joint& j) { return j.type == JointType::Revolute ? j.d : 0.0; }

// A KDL segment is (joint motion about its start's z) * f_tip, but KDL's Segment constructor takes
// the tip as it is at q = 0 and stores joint.pose(0)^-1 * f_tip: with an offset, hand it
// joint.pose(0) * f_tip (segment() below).
//  standard: base; then per joint Joint(z) * Frame::DH(a, alpha, fixed d, fixed theta); then tool.
//  modified: base * Rotx(alpha_0) Transx(a_0); then per joint Joint(z) * Rotz(fixed theta) Transz(fixed d)
//            * Rotx(alpha_i) Transx(a_i) of the next joint; then tool.
inline KDL::Segment segment(const KDL::Joint& joint, const KDL::Frame& f_tip) {
  return KDL::Segment(joint, joint.pose(0) * f_tip);
}

inline KDL::Chain kdl_chain(const Robot& robot) {
  KDL::Chain chain;
  const auto twist_and_length = [](const Joint& j) {
    return KDL::Frame(KDL::Rotation::RotX(j.alpha)) * KDL::Frame(KDL::Vector(j.a, 0, 0));
  };
  const int n = robot.dof();
  if (robot.convention == Convention::Standard) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(robot.base)));
    for (const Joint& j : robot.joints)
      chain.addSegment(segment(kdl_joint(j), KDL::Frame::DH(j.a, j.alpha, fixed_d(j), fixed_theta(j))));
  } else {
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(robot.base) * twist_and_length(robot.joints[0])));
    for (int i = 0; i < n; ++i) {
      const Joint& j = robot.joints[i];
      KDL::Frame tip = KDL::Frame(KDL::Rotation::RotZ(fixed_theta(j))) * KDL::Frame(KDL::Vector(0, 0, fixed_d(j)));
      if (i + 1 < n) tip = tip * twist_and_length(robot.joints[i + 1]);
      chain.addSegment(segment(kdl_joint(j), tip));
    }
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(robot.tool)));
  return chain;
}

}  // namespace blockrun::robot::testing
