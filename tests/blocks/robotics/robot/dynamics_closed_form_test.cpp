// The two-link planar arm in a vertical plane against its closed-form model
// (Siciliano, Sciavicco, Villani, Oriolo, "Robotics: Modelling, Planning and Control", sec. 7.3.2,
// eqs. 7.82 and after, with the motor masses and inertias set to zero).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/blocks/robotics/robot/arms.hpp"
#include "blocks/robotics/robot/dynamics.hpp"

namespace blockrun::robot {
namespace {

using test::TwoLink;

struct ClosedForm {
  Eigen::Matrix2d B, C;
  Eigen::Vector2d G;
};

ClosedForm closed_form(const TwoLink& p, double q1, double q2, double qd1, double qd2) {
  const double c1 = std::cos(q1), c2 = std::cos(q2), s2 = std::sin(q2);
  const double c12 = std::cos(q1 + q2);
  ClosedForm f;
  f.B(0, 0) = p.I1 + p.m1 * p.l1 * p.l1 + p.I2 +
              p.m2 * (p.a1 * p.a1 + p.l2 * p.l2 + 2 * p.a1 * p.l2 * c2);
  f.B(0, 1) = f.B(1, 0) = p.I2 + p.m2 * (p.l2 * p.l2 + p.a1 * p.l2 * c2);
  f.B(1, 1) = p.I2 + p.m2 * p.l2 * p.l2;
  const double h = -p.m2 * p.a1 * p.l2 * s2;
  f.C << h * qd2, h * (qd1 + qd2),  //
      -h * qd1, 0;
  f.G(0) = (p.m1 * p.l1 + p.m2 * p.a1) * p.g * c1 + p.m2 * p.l2 * p.g * c12;
  f.G(1) = p.m2 * p.l2 * p.g * c12;
  return f;
}

TEST(DynamicsClosedForm, TwoLinkPlanarArmInAVerticalPlane) {
  const TwoLink arm;
  Dynamics dyn(arm.robot());
  ASSERT_EQ(dyn.dof(), 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), vel(-3, 3);
  Eigen::MatrixXd B(2, 2), C(2, 2);
  Eigen::VectorXd G(2), h(2), cqd(2), tau(2);
  double errB = 0, errC = 0, errCqd = 0, errG = 0, errH = 0, errTau = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d q(ang(rng), ang(rng)), qd(vel(rng), vel(rng)), qdd(vel(rng), vel(rng));
    const ClosedForm f = closed_form(arm, q[0], q[1], qd[0], qd[1]);
    dyn.inertia_matrix(q, B);
    dyn.coriolis_matrix(q, qd, C);
    dyn.coriolis_torques(q, qd, cqd);
    dyn.gravity_torques(q, G);
    dyn.nonlinear_effects(q, qd, h);
    dyn.inverse_dynamics(q, qd, qdd, tau);
    errB = std::max(errB, (B - f.B).cwiseAbs().maxCoeff());
    errC = std::max(errC, (C - f.C).cwiseAbs().maxCoeff());
    errCqd = std::max(errCqd, (cqd - f.C * qd).cwiseAbs().maxCoeff());
    errG = std::max(errG, (G - f.G).cwiseAbs().maxCoeff());
    errH = std::max(errH, (h - (f.C * qd + f.G)).cwiseAbs().maxCoeff());
    errTau = std::max(errTau, (tau - (f.B * qdd + f.C * qd + f.G)).cwiseAbs().maxCoeff());
  }
  std::printf("two-link closed form, max abs error over 200 states: B %.2e  C %.2e  C*qd %.2e  "
              "G %.2e  h %.2e  tau %.2e\n",
              errB, errC, errCqd, errG, errH, errTau);
  EXPECT_LT(errB, 1e-12);
  EXPECT_LT(errC, 1e-12);
  EXPECT_LT(errCqd, 1e-12);
  EXPECT_LT(errG, 1e-12);
  EXPECT_LT(errH, 1e-12);
  EXPECT_LT(errTau, 1e-12);
}

// The same arm with its parameters scaled (theta = -q + offset, and a prismatic-free modified-DH
// description of the same geometry) gives the same physics.
TEST(DynamicsClosedForm, ModifiedDhAndScaledJointsDescribeTheSameArm) {
  const TwoLink arm;
  // Modified DH: frame i sits on joint i's axis, A_1 = Rz(theta1), A_2 = Tx(a1) Rz(theta2). The
  // com of link i is at l_i along x_i from the frame origin.
  Robot m = arm.robot();
  m.convention = Convention::Modified;
  m.joints[0].a = 0;
  m.joints[1].a = arm.a1;
  m.joints[0].com = Eigen::Vector3d(arm.l1, 0, 0);
  m.joints[1].com = Eigen::Vector3d(arm.l2, 0, 0);
  // Scaled: joint 1 turns the other way and is offset, so q1 = -(theta1 - 0.3).
  Robot s = arm.robot();
  s.joints[0].scale = -1;
  s.joints[0].offset = 0.3;
  Dynamics ds(arm.robot()), dm(m), dsc(s);
  std::mt19937 rng(11);
  Eigen::VectorXd t1(2), t2(2), t3(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q = test::random_vector(2, rng, M_PI), qd = test::random_vector(2, rng, 3),
                          qdd = test::random_vector(2, rng, 3);
    ds.inverse_dynamics(q, qd, qdd, t1);
    dm.inverse_dynamics(q, qd, qdd, t2);
    EXPECT_LT((t1 - t2).cwiseAbs().maxCoeff(), 1e-12);
    // theta1 = -q1 + 0.3: feed q1 = 0.3 - theta1, qd1 = -thetad1, and torque w.r.t. q1 is -tau1.
    const Eigen::Vector2d qs(0.3 - q[0], q[1]), qds(-qd[0], qd[1]), qdds(-qdd[0], qdd[1]);
    dsc.inverse_dynamics(qs, qds, qdds, t3);
    EXPECT_NEAR(t3[0], -t1[0], 1e-12);
    EXPECT_NEAR(t3[1], t1[1], 1e-12);
  }
}

}  // namespace
}  // namespace blockrun::robot
