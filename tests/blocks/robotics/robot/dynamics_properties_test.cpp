// Structural properties of the dynamic model on random spatial arms (both DH conventions,
// prismatic joints, scales, offsets, non-diagonal inertias, a rotated base):
// B symmetric positive definite, dB/dt - 2C skew-symmetric, C from the Christoffel symbols,
// G = dU/dq, T = 1/2 qd^T B qd, inverse/forward dynamics round trip, no heap allocation per call.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <random>

#include "tests/blocks/robotics/robot/arms.hpp"
#include "blocks/robotics/robot/dynamics.hpp"
#include "engine/error.hpp"

// Counting malloc: glibc lets the executable interpose malloc, and both operator new and Eigen's
// aligned_malloc go through it, so operator new is left to the library. Not under
// AddressSanitizer, which owns malloc itself.
#define BLOCKRUN_ALLOCATION_COUNTER_MALLOC_ONLY
#include "tests/support/allocation_counter.hpp"

namespace blockrun::robot {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Case {
  int n;
  Convention convention;
  unsigned seed;
};

class DynamicsProperties : public ::testing::TestWithParam<Case> {};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.convention == Convention::Standard ? "standard" : "modified") +
         std::to_string(info.param.n) + "dof";
}

INSTANTIATE_TEST_SUITE_P(Arms, DynamicsProperties,
                         ::testing::Values(Case{2, Convention::Standard, 1},
                                           Case{4, Convention::Standard, 2},
                                           Case{6, Convention::Standard, 3},
                                           Case{7, Convention::Modified, 4},
                                           Case{6, Convention::Modified, 5},
                                           Case{12, Convention::Standard, 6},
                                           Case{12, Convention::Modified, 7}),
                         case_name);

TEST_P(DynamicsProperties, InertiaMatrixIsSymmetricPositiveDefiniteAndMatchesRneaColumns) {
  const Case c = GetParam();
  Dynamics dyn(test::random_arm(c.n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 100);
  MatrixXd B(c.n, c.n);
  VectorXd G(c.n), tau(c.n), zero = VectorXd::Zero(c.n);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = test::random_vector(c.n, rng, M_PI);
    dyn.inertia_matrix(q, B);
    EXPECT_LT((B - B.transpose()).cwiseAbs().maxCoeff(), 1e-14 * B.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(B);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // Column j of B is the torque for qdd = e_j at rest, gravity removed.
    dyn.gravity_torques(q, G);
    for (int j = 0; j < c.n; ++j) {
      VectorXd e = VectorXd::Unit(c.n, j);
      dyn.inverse_dynamics(q, zero, e, tau);
      EXPECT_LT((tau - G - B.col(j)).cwiseAbs().maxCoeff(), 1e-12 * (1 + B.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_P(DynamicsProperties, BDotMinusTwoCIsSkewSymmetric) {
  const Case c = GetParam();
  Dynamics dyn(test::random_arm(c.n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 200);
  MatrixXd Bp(c.n, c.n), Bm(c.n, c.n), C(c.n, c.n);
  VectorXd cqd(c.n);
  const double eps = 1e-5;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = test::random_vector(c.n, rng, M_PI), qd = test::random_vector(c.n, rng, 2);
    dyn.inertia_matrix(q + eps * qd, Bp);
    dyn.inertia_matrix(q - eps * qd, Bm);
    const MatrixXd Bdot = (Bp - Bm) / (2 * eps);
    dyn.coriolis_matrix(q, qd, C);
    const MatrixXd N = Bdot - 2 * C;
    const double scale = 1 + N.cwiseAbs().maxCoeff();
    worst = std::max(worst, (N + N.transpose()).cwiseAbs().maxCoeff() / scale);
    // And C qd is the velocity part of the RNEA.
    dyn.coriolis_torques(q, qd, cqd);
    EXPECT_LT((C * qd - cqd).cwiseAbs().maxCoeff(), 1e-12 * (1 + cqd.cwiseAbs().maxCoeff()));
  }
  // Central differences at eps = 1e-5: truncation ~ eps^2 |d3B|, rounding ~ 1e-16/eps.
  std::printf("%d dof: max |N + N^T| / (1 + max|N|), N = dB/dt - 2C: %.2e\n", c.n, worst);
  // Measured 8e-11 (2 dof) to 3.7e-9 (12 dof).
  EXPECT_LT(worst, 2e-8) << "max |N + N^T| / (1 + max|N|) = " << worst;
}

// C from the polarised RNEA equals C from the Christoffel symbols of B by central differences.
TEST_P(DynamicsProperties, CoriolisMatrixEqualsChristoffelSymbolsOfB) {
  const Case c = GetParam();
  const int n = c.n;
  Dynamics dyn(test::random_arm(n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 300);
  const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2);
  const double eps = 1e-5;
  std::vector<MatrixXd> dB(static_cast<std::size_t>(n), MatrixXd(n, n));
  MatrixXd Bp(n, n), Bm(n, n), C(n, n);
  for (int k = 0; k < n; ++k) {
    const VectorXd e = VectorXd::Unit(n, k);
    dyn.inertia_matrix(q + eps * e, Bp);
    dyn.inertia_matrix(q - eps * e, Bm);
    dB[static_cast<std::size_t>(k)] = (Bp - Bm) / (2 * eps);
  }
  MatrixXd Cc = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const auto K = static_cast<std::size_t>(k), J = static_cast<std::size_t>(j),
                   I = static_cast<std::size_t>(i);
        Cc(i, j) += 0.5 * (dB[K](i, j) + dB[J](i, k) - dB[I](j, k)) * qd[k];
      }
  dyn.coriolis_matrix(q, qd, C);
  EXPECT_LT((C - Cc).cwiseAbs().maxCoeff(), 1e-8 * (1 + C.cwiseAbs().maxCoeff()));
}

TEST_P(DynamicsProperties, GravityIsTheGradientOfPotentialAndKineticEnergyIsHalfQdBQd) {
  const Case c = GetParam();
  const int n = c.n;
  Dynamics dyn(test::random_arm(n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 400);
  MatrixXd B(n, n);
  VectorXd G(n);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2);
    dyn.gravity_torques(q, G);
    const double eps = 1e-6;
    for (int k = 0; k < n; ++k) {
      const VectorXd e = VectorXd::Unit(n, k);
      const double dU = (dyn.potential_energy(q + eps * e) - dyn.potential_energy(q - eps * e)) /
                        (2 * eps);
      EXPECT_NEAR(dU, G[k], 1e-7 * (1 + G.cwiseAbs().maxCoeff()));
    }
    dyn.inertia_matrix(q, B);
    const double T = 0.5 * qd.dot(B * qd);
    EXPECT_NEAR(dyn.kinetic_energy(q, qd), T, 1e-13 * (1 + T));
  }
}

TEST_P(DynamicsProperties, InverseAndForwardDynamicsRoundTrip) {
  const Case c = GetParam();
  const int n = c.n;
  Dynamics dyn(test::random_arm(n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 500);
  VectorXd tau(n), qdd2(n), tau2(n);
  double worst_qdd = 0, worst_tau = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2),
                   qdd = test::random_vector(n, rng, 5);
    dyn.inverse_dynamics(q, qd, qdd, tau);
    dyn.forward_dynamics(q, qd, tau, qdd2);
    worst_qdd = std::max(worst_qdd, (qdd2 - qdd).cwiseAbs().maxCoeff());
    // And the other way round: random torques in, the same torques back.
    const VectorXd t = test::random_vector(n, rng, 20);
    dyn.forward_dynamics(q, qd, t, qdd2);
    dyn.inverse_dynamics(q, qd, qdd2, tau2);
    worst_tau = std::max(worst_tau, (tau2 - t).cwiseAbs().maxCoeff());
  }
  std::printf("%d dof %s: round trip max |qdd error| %.2e, max |tau error| %.2e\n", n,
              c.convention == Convention::Standard ? "standard" : "modified", worst_qdd,
              worst_tau);
  EXPECT_LT(worst_qdd, 1e-10);
  EXPECT_LT(worst_tau, 1e-10);
}

// One pass over the transforms for both: the very numbers of the two calls, bit for bit.
TEST_P(DynamicsProperties, InertiaAndEffectsTogetherAreBitForBitTheTwoCalls) {
  const Case c = GetParam();
  const int n = c.n;
  Dynamics dyn(test::random_arm(n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 700);
  MatrixXd B(n, n), B_together(n, n);
  VectorXd h(n), h_together(n);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2);
    dyn.inertia_matrix(q, B);
    dyn.nonlinear_effects(q, qd, h);
    dyn.inertia_and_effects(q, qd, B_together, h_together);
    EXPECT_EQ(std::memcmp(B.data(), B_together.data(), sizeof(double) * n * n), 0) << "trial " << trial;
    EXPECT_EQ(std::memcmp(h.data(), h_together.data(), sizeof(double) * n), 0) << "trial " << trial;
  }
}

TEST_P(DynamicsProperties, NoHeapAllocationPerCall) {
  BLOCKRUN_SKIP_UNLESS_COUNTING_MALLOC();
  const Case c = GetParam();
  const int n = c.n;
  Dynamics dyn(test::random_arm(n, c.seed, c.convention));
  std::mt19937 rng(c.seed + 600);
  const VectorXd q = test::random_vector(n, rng, M_PI), qd = test::random_vector(n, rng, 2),
                 qdd = test::random_vector(n, rng, 5);
  VectorXd tau(n), h(n), G(n), out(n);
  MatrixXd B(n, n), C(n, n);
  // Outputs may also be blocks of a larger buffer.
  MatrixXd big = MatrixXd::Zero(n + 3, n + 3);
  double E = 0;
  const long allocations = allocation_counter::count_in([&] {
    dyn.inverse_dynamics(q, qd, qdd, tau);
    dyn.nonlinear_effects(q, qd, h);
    dyn.gravity_torques(q, G);
    dyn.coriolis_torques(q, qd, out);
    dyn.inertia_matrix(q, B);
    dyn.inertia_matrix(q, big.topLeftCorner(n, n));
    dyn.inertia_and_effects(q, qd, B, h);
    dyn.coriolis_matrix(q, qd, C);
    dyn.forward_dynamics(q, qd, tau, out);
    dyn.forward_dynamics(q, qd, tau, big.col(1).head(n));
    E = dyn.total_energy(q, qd);
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(E));
}

TEST(Dynamics, RefusesWrongSizesAndAMasslessArm) {
  Robot r = test::random_arm(3, 9, Convention::Standard);
  Dynamics dyn(r);
  VectorXd q3 = VectorXd::Zero(3), q2 = VectorXd::Zero(2), out(3);
  MatrixXd B2(2, 2);
  EXPECT_THROW(dyn.inverse_dynamics(q2, q3, q3, out), Error);
  EXPECT_THROW(dyn.gravity_torques(q3, q2), Error);
  EXPECT_THROW(dyn.inertia_matrix(q3, B2), Error);
  for (Joint& j : r.joints) {
    j.mass = 0;
    j.inertia.setZero();
  }
  Dynamics massless(r);
  EXPECT_THROW(massless.forward_dynamics(q3, q3, q3, out), Error);
  // Inverse dynamics of a massless arm is simply zero.
  massless.inverse_dynamics(q3, q3, q3, out);
  EXPECT_EQ(out.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Dynamics, DhTransformMatchesItsDefinition) {
  const double a = 0.3, alpha = 0.7, d = -0.2, theta = 1.1;
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Eigen::Isometry3d S(AngleAxisd(theta, Vector3d::UnitZ()) * Translation3d(0, 0, d) *
                            Translation3d(a, 0, 0) * AngleAxisd(alpha, Vector3d::UnitX()));
  const Eigen::Isometry3d M(AngleAxisd(alpha, Vector3d::UnitX()) * Translation3d(a, 0, 0) *
                            AngleAxisd(theta, Vector3d::UnitZ()) * Translation3d(0, 0, d));
  Eigen::Matrix3d R;
  Vector3d p;
  dh_transform(Convention::Standard, a, alpha, d, theta, R, p);
  EXPECT_LT((R - S.linear()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((p - S.translation()).cwiseAbs().maxCoeff(), 1e-15);
  dh_transform(Convention::Modified, a, alpha, d, theta, R, p);
  EXPECT_LT((R - M.linear()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((p - M.translation()).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace blockrun::robot
