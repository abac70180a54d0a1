// The fixed-size code (Dynamics::Path::Fixed: chains of 1 to 6 joints, written out on plain
// doubles for each convention) against the general code (Path::General, Eigen expressions for any
// chain): every method must give the same numbers to the bit, signed zeros included, on random
// arms of every length and convention (DH standard and modified, prismatic joints, scales and
// offsets, a rotated base, axis joints as URDF gives them), on the shipped planar arm's kind of
// robot (alpha 0, exact zeros in every transform), and on inputs with exact zeros of both signs.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "blocks/robotics/robot/dynamics.hpp"
#include "tests/blocks/robotics/robot/arms.hpp"

namespace blockrun::robot {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Same bits, element by element (so +0 and -0 differ, and the same NaN matches).
::testing::AssertionResult same_bits(const MatrixXd& fixed, const MatrixXd& general) {
  if (fixed.rows() != general.rows() || fixed.cols() != general.cols())
    return ::testing::AssertionFailure() << "sizes differ";
  for (Eigen::Index j = 0; j < fixed.cols(); ++j) {
    for (Eigen::Index i = 0; i < fixed.rows(); ++i) {
      const double a = fixed(i, j), b = general(i, j);
      if (std::memcmp(&a, &b, sizeof a) != 0) {
        return ::testing::AssertionFailure()
               << "(" << i << ", " << j << "): fixed " << std::hexfloat << a << ", general " << b;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_bits(double fixed, double general) {
  return same_bits(MatrixXd::Constant(1, 1, fixed), MatrixXd::Constant(1, 1, general));
}

// An arm of axis joints (Convention::Axis, as a URDF gives): random origins and unit axes, joint
// 2 and every 5th after it prismatic, and joint 1 about +z with an identity origin rotation (the
// exact zeros of a typical URDF).
Robot random_axis_arm(int n, unsigned seed) {
  Robot r = test::random_arm(n, seed, Convention::Standard);
  r.convention = Convention::Axis;
  std::mt19937 rng(seed + 7);
  std::uniform_real_distribution<double> len(-0.5, 0.5);
  std::normal_distribution<double> normal(0, 1);
  for (int i = 0; i < n; ++i) {
    Joint& j = r.joints[static_cast<std::size_t>(i)];
    j.origin = Eigen::Isometry3d::Identity();
    if (i != 1) j.origin.linear() = test::random_rotation(rng);
    j.origin.translation() = Eigen::Vector3d(len(rng), len(rng), len(rng));
    j.axis = i == 1 ? Eigen::Vector3d::UnitZ()
                    : Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    j.a = j.alpha = j.d = j.theta = 0;
  }
  return r;
}

// A planar arm like diagrams/robots/planar2.json, n links: alpha 0, d 0, the com on the link's
// x axis and a diagonal inertia, so B, h and the transforms hold exact zeros.
Robot planar_arm(int n, Convention convention) {
  Robot r;
  r.name = "planar";
  r.convention = convention;
  r.gravity = Eigen::Vector3d(0, -9.81, 0);
  for (int i = 0; i < n; ++i) {
    Joint j;
    j.a = 1.0 - 0.1 * i;
    j.mass = 5.0 - 0.5 * i;
    j.com = Eigen::Vector3d(-j.a / 2, 0, 0);
    j.inertia = Eigen::Vector3d(0.001, j.mass * 1.0012 / 12, j.mass * 1.0012 / 12).asDiagonal();
    j.has_inertia = true;
    r.joints.push_back(j);
  }
  return r;
}

// Every method of the two Dynamics objects on q, qd, qdd, tau.
void expect_same_numbers(Dynamics& fixed, Dynamics& general, const VectorXd& q, const VectorXd& qd,
                         const VectorXd& qdd, const VectorXd& tau) {
  const int n = fixed.dof();
  VectorXd a(n), b(n);
  MatrixXd A(n, n), Bm(n, n);
  // A method's vector (or matrix) from both objects, compared.
  const auto same_vector = [&](const char* what, const auto& call) {
    call(fixed, a);
    call(general, b);
    EXPECT_TRUE(same_bits(a, b)) << what;
  };
  const auto same_matrix = [&](const char* what, const auto& call) {
    call(fixed, A);
    call(general, Bm);
    EXPECT_TRUE(same_bits(A, Bm)) << what;
  };
  same_vector("inverse_dynamics", [&](Dynamics& d, VectorXd& out) { d.inverse_dynamics(q, qd, qdd, out); });
  same_vector("nonlinear_effects", [&](Dynamics& d, VectorXd& out) { d.nonlinear_effects(q, qd, out); });
  same_vector("gravity_torques", [&](Dynamics& d, VectorXd& out) { d.gravity_torques(q, out); });
  same_vector("coriolis_torques", [&](Dynamics& d, VectorXd& out) { d.coriolis_torques(q, qd, out); });
  same_matrix("inertia_matrix", [&](Dynamics& d, MatrixXd& out) { d.inertia_matrix(q, out); });
  fixed.inertia_and_effects(q, qd, A, a);
  general.inertia_and_effects(q, qd, Bm, b);
  EXPECT_TRUE(same_bits(A, Bm)) << "inertia_and_effects B";
  EXPECT_TRUE(same_bits(a, b)) << "inertia_and_effects h";
  same_matrix("coriolis_matrix", [&](Dynamics& d, MatrixXd& out) { d.coriolis_matrix(q, qd, out); });
  same_vector("forward_dynamics", [&](Dynamics& d, VectorXd& out) { d.forward_dynamics(q, qd, tau, out); });
  EXPECT_TRUE(same_bits(fixed.kinetic_energy(q, qd), general.kinetic_energy(q, qd)));
  EXPECT_TRUE(same_bits(fixed.potential_energy(q), general.potential_energy(q)));
}

// Random inputs, then the special ones: all zero, negative zeros, and a mix with exact zeros.
void expect_same_numbers_on_inputs(const Robot& robot, unsigned seed) {
  const int n = robot.dof();
  Dynamics fixed(robot), general(robot, Dynamics::Path::General);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 3.0),
                   qdd = test::random_vector(n, rng, 5.0), tau = test::random_vector(n, rng, 20.0);
    expect_same_numbers(fixed, general, q, qd, qdd, tau);
    if (::testing::Test::HasFailure()) return;
  }
  const VectorXd zero = VectorXd::Zero(n), minus_zero = VectorXd::Constant(n, -0.0);
  VectorXd mixed = test::random_vector(n, rng, 1.0);
  for (int i = 0; i < n; i += 2) mixed[i] = i % 4 == 0 ? 0.0 : -0.0;
  expect_same_numbers(fixed, general, zero, zero, zero, zero);
  expect_same_numbers(fixed, general, minus_zero, minus_zero, minus_zero, minus_zero);
  expect_same_numbers(fixed, general, mixed, minus_zero, zero, mixed);
  expect_same_numbers(fixed, general, zero, mixed, minus_zero, mixed);
  const VectorXd half_pi = VectorXd::Constant(n, M_PI / 2);
  expect_same_numbers(fixed, general, half_pi, mixed, zero, zero);
}

TEST(DynamicsFixedSize, StandardDhArmsOfOneToSixJointsGiveTheGeneralCodesBits) {
  for (int n = 1; n <= 6; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expect_same_numbers_on_inputs(test::random_arm(n, 10 + n, Convention::Standard), 100 + n);
    expect_same_numbers_on_inputs(test::random_arm(n, 20 + n, Convention::Standard, false, false), 200 + n);
  }
}

TEST(DynamicsFixedSize, ModifiedDhArmsOfOneToSixJointsGiveTheGeneralCodesBits) {
  for (int n = 1; n <= 6; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expect_same_numbers_on_inputs(test::random_arm(n, 30 + n, Convention::Modified), 300 + n);
    expect_same_numbers_on_inputs(test::random_arm(n, 40 + n, Convention::Modified, false, false), 400 + n);
  }
}

TEST(DynamicsFixedSize, AxisJointArmsOfOneToSixJointsGiveTheGeneralCodesBits) {
  for (int n = 1; n <= 6; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expect_same_numbers_on_inputs(random_axis_arm(n, 50 + n), 500 + n);
  }
}

TEST(DynamicsFixedSize, PlanarArmsWithExactZerosGiveTheGeneralCodesBits) {
  for (int n = 1; n <= 6; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expect_same_numbers_on_inputs(planar_arm(n, Convention::Standard), 600 + n);
    expect_same_numbers_on_inputs(planar_arm(n, Convention::Modified), 700 + n);
    expect_same_numbers_on_inputs(test::TwoLink{}.robot(), 800 + n);
  }
}

TEST(DynamicsFixedSize, ChainsLongerThanSixRunTheGeneralCode) {
  // No fixed-size code past six joints: the two paths are then the same code.
  expect_same_numbers_on_inputs(test::random_arm(7, 61, Convention::Standard), 900);
  expect_same_numbers_on_inputs(test::random_arm(9, 62, Convention::Modified), 901);
}

}  // namespace
}  // namespace blockrun::robot
