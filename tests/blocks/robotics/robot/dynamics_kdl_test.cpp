// Cross-check against Orocos KDL: ChainDynParam (JntToMass, JntToCoriolis, JntToGravity) and
// ChainIdSolver_RNE, for spatial arms with non-diagonal inertias, offset coms, non-zero alphas,
// prismatic joints, joint scales and offsets and a rotated, translated base.
//
// Building the KDL chain to match our convention: a KDL segment is joint-then-f_tip, and its
// RigidBodyInertia is expressed in the segment's tip frame with the com relative to that frame.
//  - standard DH: one segment per joint, Joint(RotZ|TransZ, scale, offset) then
//    Frame::DH(a, alpha, d, theta) with the joint's own variable left out; the tip is DH frame i,
//    which is where our com and inertia live.
//  - modified DH: the joint comes after the fixed part, so each joint is two segments: a fixed
//    Frame::DH_Craig1989(a_{i-1}, alpha_{i-1}, 0, 0), then the joint with f_tip Transz(d) (or
//    Rotz(theta) for a prismatic joint) carrying the inertia; its tip is again DH frame i.
//  - KDL's Segment takes f_tip as the tip pose at q = 0 *including* the joint offset (it stores
//    joint.pose(0)^-1 * f_tip), so the f_tip passed is joint.pose(0) * tip; otherwise the offset
//    cancels out of the pose.
//  - base and tool are fixed segments; gravity is given to KDL in the chain root (world) frame.
// KDL's JntToCoriolis returns the vector C(q, qd) qd, not the matrix.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <random>

#include "tests/blocks/robotics/robot/arms.hpp"
#include "blocks/robotics/robot/dynamics.hpp"

namespace blockrun::robot {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

KDL::RigidBodyInertia to_kdl(const Joint& j) {
  const Eigen::Matrix3d& I = j.inertia;
  return KDL::RigidBodyInertia(j.mass, KDL::Vector(j.com.x(), j.com.y(), j.com.z()),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                                                      I(1, 2)));
}

KDL::Chain to_kdl(const Robot& r) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(r.base)));
  for (const Joint& j : r.joints) {
    const bool prismatic = j.type == JointType::Prismatic;
    const KDL::Joint joint(prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ, j.scale, j.offset);
    if (r.convention == Convention::Standard) {
      const KDL::Frame tip = prismatic ? KDL::Frame::DH(j.a, j.alpha, 0, j.theta)
                                       : KDL::Frame::DH(j.a, j.alpha, j.d, 0);
      chain.addSegment(KDL::Segment(joint, joint.pose(0) * tip, to_kdl(j)));
    } else {
      chain.addSegment(
          KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame::DH_Craig1989(j.a, j.alpha, 0, 0)));
      const KDL::Frame tip = prismatic ? KDL::Frame(KDL::Rotation::RotZ(j.theta))
                                       : KDL::Frame(KDL::Vector(0, 0, j.d));
      chain.addSegment(KDL::Segment(joint, joint.pose(0) * tip, to_kdl(j)));
    }
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(r.tool)));
  return chain;
}

KDL::JntArray to_kdl(const VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

struct KdlCase {
  int n;
  Convention convention;
  unsigned seed;
  Eigen::Vector3d gravity;
};

class DynamicsVersusKdl : public ::testing::TestWithParam<KdlCase> {};

INSTANTIATE_TEST_SUITE_P(
    Arms, DynamicsVersusKdl,
    ::testing::Values(KdlCase{4, Convention::Standard, 21, {0, 0, -9.81}},
                      KdlCase{6, Convention::Standard, 22, {0, 0, -9.81}},
                      KdlCase{7, Convention::Standard, 23, {1.5, -2.0, -9.0}},
                      KdlCase{12, Convention::Standard, 24, {0, 0, -9.81}},
                      KdlCase{4, Convention::Modified, 25, {0, 0, -9.81}},
                      KdlCase{6, Convention::Modified, 26, {0.5, 3.0, -8.0}},
                      KdlCase{12, Convention::Modified, 27, {0, 0, -9.81}}),
    [](const ::testing::TestParamInfo<KdlCase>& info) {
      return std::string(info.param.convention == Convention::Standard ? "standard" : "modified") +
             std::to_string(info.param.n) + "dof_" + std::to_string(info.index);
    });

TEST_P(DynamicsVersusKdl, MassCoriolisGravityAndInverseDynamicsAgree) {
  const KdlCase c = GetParam();
  const int n = c.n;
  Robot robot = test::random_arm(n, c.seed, c.convention);
  robot.gravity = c.gravity;
  int prismatic = 0;
  for (const Joint& j : robot.joints) prismatic += j.type == JointType::Prismatic;
  if (n >= 4) ASSERT_GT(prismatic, 0);
  Dynamics dyn(robot);
  const KDL::Chain chain = to_kdl(robot);
  ASSERT_EQ(chain.getNrOfJoints(), static_cast<unsigned>(n));
  const KDL::Vector g(c.gravity.x(), c.gravity.y(), c.gravity.z());
  KDL::ChainDynParam param(chain, g);
  KDL::ChainIdSolver_RNE rne(chain, g);
  KDL::JntSpaceInertiaMatrix H(static_cast<unsigned>(n));
  KDL::JntArray cor(static_cast<unsigned>(n)), grav(static_cast<unsigned>(n)),
      tk(static_cast<unsigned>(n));
  KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());

  std::mt19937 rng(c.seed + 1000);
  MatrixXd B(n, n);
  VectorXd cqd(n), G(n), tau(n);
  double eB = 0, eC = 0, eG = 0, eT = 0, scale_B = 0, scale_T = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2),
                   qdd = test::random_vector(n, rng, 5);
    const KDL::JntArray kq = to_kdl(q), kqd = to_kdl(qd), kqdd = to_kdl(qdd);
    ASSERT_EQ(param.JntToMass(kq, H), 0);
    ASSERT_EQ(param.JntToCoriolis(kq, kqd, cor), 0);
    ASSERT_EQ(param.JntToGravity(kq, grav), 0);
    ASSERT_GE(rne.CartToJnt(kq, kqd, kqdd, fext, tk), 0);
    dyn.inertia_matrix(q, B);
    dyn.coriolis_torques(q, qd, cqd);
    dyn.gravity_torques(q, G);
    dyn.inverse_dynamics(q, qd, qdd, tau);
    eB = std::max(eB, (B - H.data).cwiseAbs().maxCoeff());
    eC = std::max(eC, (cqd - cor.data).cwiseAbs().maxCoeff());
    // KDL's JntToGravity returns G(q), the torques that hold the arm (same sign as ours).
    eG = std::max(eG, (G - grav.data).cwiseAbs().maxCoeff());
    eT = std::max(eT, (tau - tk.data).cwiseAbs().maxCoeff());
    scale_B = std::max(scale_B, B.cwiseAbs().maxCoeff());
    scale_T = std::max(scale_T, tau.cwiseAbs().maxCoeff());
  }
  std::printf("KDL %2d dof %s (%d prismatic): max abs error B %.2e (|B| <= %.1f)  C*qd %.2e  "
              "G %.2e  tau %.2e (|tau| <= %.1f)\n",
              n, c.convention == Convention::Standard ? "standard" : "modified", prismatic, eB,
              scale_B, eC, eG, eT, scale_T);
  EXPECT_LT(eB, 1e-10);
  EXPECT_LT(eC, 1e-10);
  EXPECT_LT(eG, 1e-10);
  EXPECT_LT(eT, 1e-10);
}

}  // namespace
}  // namespace blockrun::robot
