// The pseudo-inverse and damped least-squares inverse against their formulas, manipulability,
// and the null-space term: J qdot0 = 0 and the objectives' gradients.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/error.hpp"
#include "tests/blocks/robotics/robot/robot_test_support.hpp"
#include "tests/support/support.hpp"

namespace blockrun::robot {
namespace {

using testing::shipped_robot;

Eigen::MatrixXd inverse_of(const Eigen::MatrixXd& J, double damping = 0) {
  JacobianInverse inverse(J.rows(), J.cols(), damping);
  Eigen::MatrixXd Jinv(J.cols(), J.rows());
  inverse.compute(J, Jinv);
  return Jinv;
}

using blockrun::test::max_abs;

TEST(PseudoInverse, SquareRegularIsTheInverse) {
  std::srand(1);
  for (int k = 0; k < 20; ++k) {
    const Eigen::MatrixXd J = Eigen::MatrixXd::Random(4, 4) + 2 * Eigen::MatrixXd::Identity(4, 4);
    EXPECT_LT(max_abs(inverse_of(J) - J.inverse()), 1e-12);
  }
}

TEST(PseudoInverse, FullRowRankIsTheRightInverseFormula) {
  std::srand(2);
  for (int k = 0; k < 20; ++k) {
    const Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 5);
    const Eigen::MatrixXd formula = J.transpose() * (J * J.transpose()).inverse();  // J^T (J J^T)^-1
    EXPECT_LT(max_abs(inverse_of(J) - formula), 1e-12);
  }
}

TEST(PseudoInverse, FullColumnRankIsTheLeftInverseFormula) {
  std::srand(3);
  const Eigen::MatrixXd J = Eigen::MatrixXd::Random(6, 4);
  const Eigen::MatrixXd formula = (J.transpose() * J).inverse() * J.transpose();  // (J^T J)^-1 J^T
  EXPECT_LT(max_abs(inverse_of(J) - formula), 1e-12);
}

// Rank-deficient: the four Moore-Penrose conditions.
TEST(PseudoInverse, RankDeficientSatisfiesThePenroseConditions) {
  std::srand(4);
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(4, 6);
  J.row(3) = J.row(0) - 2 * J.row(1);  // rank 3
  const Eigen::MatrixXd P = inverse_of(J);
  EXPECT_LT(max_abs(J * P * J - J), 1e-12);
  EXPECT_LT(max_abs(P * J * P - P), 1e-12);
  EXPECT_LT(max_abs((J * P).transpose() - J * P), 1e-12);
  EXPECT_LT(max_abs((P * J).transpose() - P * J), 1e-12);
  // And it is the one Eigen's complete orthogonal decomposition gives.
  EXPECT_LT(max_abs(P - J.completeOrthogonalDecomposition().pseudoInverse()), 1e-10);
}

// MATLAB's tolerance: singular values below max(m, n) * eps * sigma_max count as zero.
TEST(PseudoInverse, UsesMatlabsTolerance) {
  const double eps = std::numeric_limits<double>::epsilon();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 3);
  J(0, 0) = 1;
  J(1, 1) = 3 * eps * 0.9;  // below max(m, n) * eps * sigma_max = 3 * eps: dropped
  Eigen::MatrixXd P = inverse_of(J);
  EXPECT_DOUBLE_EQ(P(0, 0), 1);
  EXPECT_EQ(P(1, 1), 0);
  J(1, 1) = 3 * eps * 1.5;  // above: kept
  P = inverse_of(J);
  EXPECT_NEAR(P(1, 1) * J(1, 1), 1, 1e-12);
  EXPECT_EQ(max_abs(inverse_of(Eigen::MatrixXd::Zero(3, 4))), 0);
}

TEST(DampedInverse, IsTheDampedLeastSquaresFormula) {
  std::srand(5);
  for (const double lambda : {1e-3, 0.05, 0.5}) {
    for (const auto& [m, n] : {std::pair{3, 4}, {4, 4}, {6, 4}, {2, 3}}) {
      Eigen::MatrixXd J = Eigen::MatrixXd::Random(m, n);
      if (m == 4) J.row(3) = J.row(2);  // singular: DLS still defined
      // The formula in long double: J J^T + lambda^2 I is ill-conditioned for a singular J and a
      // small lambda, and the entries grow to ~1/(2 lambda).
      using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
      const LongMatrix Jl = J.cast<long double>();
      const LongMatrix formula_l =
          Jl.transpose() * (Jl * Jl.transpose() + lambda * lambda * LongMatrix::Identity(m, m)).inverse();
      const Eigen::MatrixXd formula = formula_l.cast<double>();
      // Along a singular direction a rounding error e in J moves the inverse by ~e / lambda^2.
      const double tolerance = 1e-14 * std::max(1.0, max_abs(formula)) / std::min(1.0, lambda * lambda);
      EXPECT_LT(max_abs(inverse_of(J, lambda) - formula), tolerance)
          << m << "x" << n << " lambda " << lambda;
    }
  }
}

TEST(DampedInverse, RefusesNegativeDamping) { EXPECT_THROW(JacobianInverse(3, 4, -0.1), Error); }

// SCARA, task x, y, z, phi: det J = -a1 a2 sin(theta2) * (-1) * 1, so w = 0.25 |sin theta2|.
TEST(Manipulability, ScaraIsQuarterSinTheta2) {
  Kinematics kin(shipped_robot("scara"), task_from_names({"x", "y", "z", "phi"}));
  std::mt19937 rng(21);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = testing::random_configuration(kin.robot(), rng);
    kin.update(q);
    EXPECT_NEAR(kin.manipulability(), 0.25 * std::abs(std::sin(q(1))), 1e-14);
  }
  kin.update(Eigen::Vector4d(0.3, 0, 0.5, 0));  // stretched: singular
  EXPECT_NEAR(kin.manipulability(), 0, 1e-9);
}

// --- null space ---------------------------------------------------------------------------

// Five-point central differences with h = 1e-4: truncation ~h^4, rounding ~eps/h: ~1e-12.
Eigen::VectorXd five_point_gradient(NullSpace& ns, const Eigen::VectorXd& q, double h = 1e-4) {
  Eigen::VectorXd grad(q.size());
  for (int i = 0; i < q.size(); ++i) {
    const auto at = [&](double step) {
      Eigen::VectorXd p = q;
      p(i) += step;
      return ns.value(p);
    };
    grad(i) = (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12 * h);
  }
  return grad;
}

TEST(NullSpace, JointLimitsObjectiveAndGradient) {
  const Robot scara = shipped_robot("scara");
  NullSpace ns(scara, Objective::JointLimits, 1.0);
  // At the middle of every range w = 0 and grad w = 0.
  Eigen::Vector4d middle;
  for (int i = 0; i < 4; ++i) middle(i) = (scara.joints[i].q_min + scara.joints[i].q_max) / 2;
  EXPECT_NEAR(ns.value(middle), 0, 1e-15);
  std::mt19937 rng(31);
  Eigen::VectorXd grad(4);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = testing::random_configuration(scara, rng);
    double expected = 0;
    Eigen::VectorXd expected_grad(4);
    for (int i = 0; i < 4; ++i) {
      const double range = scara.joints[i].q_max - scara.joints[i].q_min;
      expected += std::pow((q(i) - middle(i)) / range, 2);
      expected_grad(i) = -(q(i) - middle(i)) / (range * range) / 4;
    }
    EXPECT_NEAR(ns.value(q), -expected / 8, 1e-15);
    ns.gradient(q, grad);
    EXPECT_LT(max_abs(grad - expected_grad), 1e-15);
    EXPECT_LT(max_abs(grad - five_point_gradient(ns, q)), 1e-10);
  }
}

TEST(NullSpace, ManipulabilityGradientIsAccurateToOneInABillion) {
  std::mt19937 rng(32);
  // SCARA analytically: w = 0.25 |sin q2|, grad w = (0, 0.25 cos q2 sign(sin q2), 0, 0).
  NullSpace scara(shipped_robot("scara"), Objective::Manipulability, 1.0, task_from_names({"x", "y", "z", "phi"}));
  Eigen::VectorXd grad(4);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q = testing::random_configuration(shipped_robot("scara"), rng);
    if (std::abs(std::sin(q(1))) < 0.05) q(1) += 0.2;  // keep away from the kink at sin q2 = 0
    scara.gradient(q, grad);
    const Eigen::Vector4d expected(0, 0.25 * std::cos(q(1)) * (std::sin(q(1)) > 0 ? 1 : -1), 0, 0);
    EXPECT_LT((grad - expected).norm(), 1e-9 * expected.norm()) << q.transpose();
  }
  // arm4 and the modified-DH arm against five-point differences.
  for (const Robot& robot : {shipped_robot("arm4"), testing::modified_dh_arm(), shipped_robot("planar3")}) {
    const Task task = robot.name == "planar3" ? task_from_names({"x", "y"}) : default_task();
    NullSpace ns(robot, Objective::Manipulability, 1.0, task);
    Eigen::VectorXd g(robot.dof());
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = testing::random_configuration(robot, rng);
      ns.gradient(q, g);
      const Eigen::VectorXd reference = five_point_gradient(ns, q);
      EXPECT_LT((g - reference).norm(), 1e-9 * reference.norm()) << robot.name << " q = " << q.transpose() << " w = " << ns.value(q);
    }
  }
}

// qdot0 = (I - Jpinv J) k0 grad w stays in the null space of J: J qdot0 = 0.
TEST(NullSpace, TermLeavesTheTaskAlone) {
  struct Case {
    Robot robot;
    std::vector<std::string> task;
  };
  const std::vector<Case> cases = {{shipped_robot("scara"), {"x", "y", "z"}},
                                   {shipped_robot("planar3"), {"x", "y"}},
                                   {shipped_robot("arm4"), {"x", "y", "z"}},
                                   {testing::modified_dh_arm(), {"x", "y", "z"}}};
  std::mt19937 rng(33);
  for (const Case& c : cases) {
    const Task task = task_from_names(c.task);
    Kinematics kin(c.robot, task);
    JacobianInverse inverse(kin.task_size(), kin.dof());
    Eigen::MatrixXd J(kin.task_size(), kin.dof()), Jpinv(kin.dof(), kin.task_size());
    Eigen::VectorXd qdot0(kin.dof()), grad(kin.dof());
    for (const Objective objective : {Objective::JointLimits, Objective::Manipulability}) {
      if (objective == Objective::JointLimits && c.robot.name == "craig4") continue;  // no finite limits
      NullSpace ns(c.robot, objective, 2.5, task);
      for (int k = 0; k < 20; ++k) {
        const Eigen::VectorXd q = testing::random_configuration(c.robot, rng);
        kin.update(q);
        kin.jacobian(J);
        inverse.compute(J, Jpinv);
        const double w = ns.compute(q, J, Jpinv, qdot0);
        EXPECT_EQ(w, ns.value(q));
        EXPECT_LT((J * qdot0).cwiseAbs().maxCoeff(), 1e-12) << c.robot.name << " q = " << q.transpose();
        ns.gradient(q, grad);
        const Eigen::VectorXd expected =
            (Eigen::MatrixXd::Identity(kin.dof(), kin.dof()) - Jpinv * J) * 2.5 * grad;
        EXPECT_LT((qdot0 - expected).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
  }
}

TEST(NullSpace, ZeroGainTurnsTheTermOff) {
  const Robot scara = shipped_robot("scara");
  NullSpace ns(scara, Objective::JointLimits, 0.0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 4), Jpinv = inverse_of(J);
  Eigen::VectorXd qdot0 = Eigen::VectorXd::Ones(4);
  const double w = ns.compute(Eigen::Vector4d(0.1, 0.2, 0.5, 0), J, Jpinv, qdot0);
  EXPECT_EQ(qdot0.norm(), 0);
  EXPECT_LT(w, 0);
}

TEST(NullSpace, JointLimitsNeedFiniteLimits) {
  Robot robot = shipped_robot("planar3");
  robot.joints[1].q_max = std::numeric_limits<double>::infinity();
  try {
    NullSpace ns(robot, Objective::JointLimits, 1.0);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("robot 'planar3', joint 2"), std::string::npos) << what;
    EXPECT_NE(what.find("finite limits"), std::string::npos) << what;
  }
  EXPECT_THROW(NullSpace(testing::modified_dh_arm(), Objective::JointLimits, 1.0), Error);
  EXPECT_NO_THROW(NullSpace(testing::modified_dh_arm(), Objective::Manipulability, 1.0));
  EXPECT_THROW(NullSpace(robot, Objective::Manipulability, -1.0), Error);
}

TEST(NullSpace, ObjectiveNames) {
  EXPECT_EQ(objective_from_name("joint_limits"), Objective::JointLimits);
  EXPECT_EQ(objective_from_name("manipulability"), Objective::Manipulability);
  try {
    objective_from_name("joint_limit");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'joint_limits'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace blockrun::robot
