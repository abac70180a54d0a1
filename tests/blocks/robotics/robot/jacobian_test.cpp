// Jacobians against central differences of forward kinematics, and forward kinematics and the
// geometric Jacobian against Orocos KDL at random configurations.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "tests/blocks/robotics/robot/robot_test_support.hpp"
#include "tests/support/support.hpp"

namespace blockrun::robot {
namespace {

using testing::shipped_robot;

// Central differences with h = 1e-6 carry ~1e-10 of rounding and truncation error.
constexpr double kDifferenceTolerance = 1e-8;
constexpr double kKdlTolerance = 1e-12;
constexpr int kRandomConfigurations = 200;

using blockrun::test::max_abs;

std::vector<Robot> arms() {
  return {shipped_robot("scara"), shipped_robot("planar3"), shipped_robot("arm4"), testing::modified_dh_arm(),
          testing::twisted_standard_arm()};
}

TEST(Jacobian, GeometricMatchesCentralDifferencesOfForwardKinematics) {
  std::mt19937 rng(11);
  for (const Robot& robot : arms()) {
    Kinematics kin(robot);
    Eigen::MatrixXd J(6, robot.dof());
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(robot, rng);
      kin.update(q);
      kin.geometric_jacobian(J);
      const Eigen::MatrixXd numeric = testing::numerical_geometric_jacobian(robot, q);
      EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), kDifferenceTolerance)
          << robot.name << " q = " << q.transpose() << "\nJ =\n" << J << "\nnumeric =\n" << numeric;
    }
  }
}

// The SCARA's third column is the prismatic joint moving along -z (scale -1).
TEST(Jacobian, ScaraPrismaticColumnPointsDown) {
  Kinematics kin(shipped_robot("scara"));
  kin.update(Eigen::Vector4d(0.4, -0.3, 0.5, 0.2));
  Eigen::MatrixXd J(6, 4);
  kin.geometric_jacobian(J);
  EXPECT_LT((J.col(2) - (Eigen::VectorXd(6) << 0, 0, -1, 0, 0, 0).finished()).norm(), 1e-15);
  EXPECT_LT((J.col(3) - (Eigen::VectorXd(6) << 0, 0, 0, 0, 0, 1).finished()).norm(), 1e-15);
}

TEST(Jacobian, TaskRowsMatchCentralDifferencesOfTheTaskVector) {
  std::mt19937 rng(12);
  const std::vector<std::pair<Robot, std::vector<std::string>>> cases = {
      {shipped_robot("scara"), {"x", "y", "z", "phi"}},
      {shipped_robot("scara"), {"phi", "x"}},
      {shipped_robot("planar3"), {"x", "y", "phi"}},
      {shipped_robot("arm4"), {"x", "y", "z"}},
      {shipped_robot("arm4"), {"z", "x"}},
      {testing::modified_dh_arm(), {"y", "z", "x"}},
      {testing::twisted_standard_arm(), {"x", "y", "z"}},
  };
  for (const auto& [robot, names] : cases) {
    Kinematics kin(robot, task_from_names(names));
    Eigen::MatrixXd J(kin.task_size(), robot.dof());
    for (int k = 0; k < 30; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(robot, rng);
      const Eigen::MatrixXd numeric = testing::numerical_task_jacobian(kin, q);
      kin.update(q);
      kin.jacobian(J);
      EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), kDifferenceTolerance)
          << robot.name << " q = " << q.transpose() << "\nJ =\n" << J << "\nnumeric =\n" << numeric;
    }
  }
}

// dJ/dq_k against central differences of J (geometric and task rows).
TEST(Jacobian, DerivativeMatchesCentralDifferencesOfTheJacobian) {
  std::mt19937 rng(14);
  constexpr double h = 1e-6;
  for (const Robot& robot : arms()) {
    const std::vector<std::string> names =
        why_phi_is_undefined(robot).empty() ? std::vector<std::string>{"x", "phi", "z"}
                                            : std::vector<std::string>{"z", "y"};
    Kinematics kin(robot, task_from_names(names));
    const int n = robot.dof(), m = kin.task_size();
    Eigen::MatrixXd dJ(6, n), dJ_task(m, n), Jp(6, n), Jm(6, n), Jp_task(m, n), Jm_task(m, n);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = testing::random_configuration(robot, rng);
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp(k) += h;
        qm(k) -= h;
        kin.update(qp);
        kin.geometric_jacobian(Jp);
        kin.jacobian(Jp_task);
        kin.update(qm);
        kin.geometric_jacobian(Jm);
        kin.jacobian(Jm_task);
        kin.update(q);
        kin.geometric_jacobian_derivative(k, dJ);
        kin.jacobian_derivative(k, dJ_task);
        EXPECT_LT(max_abs(dJ - (Jp - Jm) / (2 * h)), kDifferenceTolerance) << robot.name << " k = " << k;
        EXPECT_LT(max_abs(dJ_task - (Jp_task - Jm_task) / (2 * h)), kDifferenceTolerance) << robot.name;
      }
    }
  }
}

TEST(Jacobian, ForwardKinematicsAndGeometricJacobianMatchKdl) {
  std::mt19937 rng(13);
  for (const Robot& robot : arms()) {
    const KDL::Chain chain = testing::kdl_chain(robot);
    ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), robot.dof());
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    Kinematics kin(robot);
    Eigen::MatrixXd J(6, robot.dof());
    KDL::JntArray q_kdl(robot.dof());
    KDL::Frame frame;
    KDL::Jacobian J_kdl(robot.dof());
    double fk_error = 0, jacobian_error = 0;
    for (int k = 0; k < kRandomConfigurations; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(robot, rng);
      q_kdl.data = q;
      ASSERT_GE(fk.JntToCart(q_kdl, frame), 0);
      ASSERT_GE(jac.JntToJac(q_kdl, J_kdl), 0);
      kin.update(q);
      kin.geometric_jacobian(J);
      // KDL's Jacobian: expressed in the base frame, reference point at the end effector, rows
      // (v, omega): the same convention.
      fk_error = std::max(fk_error, (kin.pose().matrix() - testing::from_kdl(frame)).cwiseAbs().maxCoeff());
      jacobian_error = std::max(jacobian_error, (J - J_kdl.data).cwiseAbs().maxCoeff());
      // And the free function agrees with the object.
      EXPECT_LT((forward_kinematics(robot, q).matrix() - kin.pose().matrix()).cwiseAbs().maxCoeff(), 1e-15);
    }
    EXPECT_LT(fk_error, kKdlTolerance) << robot.name;
    EXPECT_LT(jacobian_error, kKdlTolerance) << robot.name;
    std::printf("[ KDL ] %-8s %d configurations: max |FK - KDL| %.3g, max |J - KDL| %.3g\n", robot.name.c_str(),
                kRandomConfigurations, fk_error, jacobian_error);
  }
}

}  // namespace
}  // namespace blockrun::robot
