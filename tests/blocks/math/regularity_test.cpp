// The Product block's regularity test (blocks/common/regularity.hpp): the Hadamard lower bound of
// rcond against the exact rcond, and the block's decision near eps on both of its paths (the
// fixed-size "/*" solve up to 6x6, the general LU beyond).
#include "blocks/common/regularity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using blockrun::blocks::regularity::kClearlyRegular;
using blockrun::blocks::regularity::norm1;
using blockrun::blocks::regularity::rcond_lower_bound;

namespace {
double exact_rcond(const Eigen::MatrixXd& a) { return 1.0 / (norm1(a) * norm1(Eigen::MatrixXd(a.inverse()))); }
double bound_of(const Eigen::MatrixXd& a) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  return rcond_lower_bound(a, norm1(a), lu.matrixLU().diagonal());
}
// A random n x n matrix with singular values from 1 down to 1 / condition.
Eigen::MatrixXd with_condition(int n, double condition, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  auto orthogonal = [&] {
    Eigen::MatrixXd g(n, n);
    for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = normal(rng);
    return Eigen::MatrixXd(g.householderQr().householderQ());
  };
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s(i) = n == 1 ? 1 : std::pow(condition, -static_cast<double>(i) / (n - 1));
  return orthogonal() * s.asDiagonal() * orthogonal();
}
using blockrun::test::registry;
}  // namespace

TEST(Regularity, BoundWorkedByHand) {
  // A = [[2,1],[1,3]]: ||A||_1 = 4, det 5, column norms^2 5 and 10, so the bound is
  // 5 * sqrt(5) / (2 * 4 * sqrt(50)) = 5 / (8 sqrt(10)); inv(A) = [[3,-1],[-1,2]] / 5 has
  // ||inv(A)||_1 = 0.8, so rcond = 1 / 3.2.
  Eigen::Matrix2d a;
  a << 2, 1, 1, 3;
  EXPECT_DOUBLE_EQ(norm1(a), 4);
  EXPECT_DOUBLE_EQ(rcond_lower_bound(a, 4, Eigen::Vector2d(2, 2.5)), 5 / (8 * std::sqrt(10.0)));  // |det| = 2 * 2.5
  EXPECT_DOUBLE_EQ(exact_rcond(a), 1 / 3.2);
  // The identity: rcond 1, bound 1/n.
  EXPECT_DOUBLE_EQ(bound_of(Eigen::MatrixXd::Identity(4, 4)), 0.25);
}

TEST(Regularity, BoundNeverExceedsTheExactRcond) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log_condition(0, 14);
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + trial % 8;
    const Eigen::MatrixXd a = with_condition(n, std::pow(10, log_condition(rng)), rng);
    const double exact = exact_rcond(a), bound = bound_of(a);
    ASSERT_GT(bound, 0) << a;
    ASSERT_LE(bound, exact * (1 + 1e-9)) << "n = " << n << ", rcond " << exact << "\n" << a;
  }
}

TEST(Regularity, BoundGivesNoAnswerOutsideTheSafeRange) {
  // A zero pivot, a non-finite norm, and scales where the products could over- or underflow
  // (entries 2^-300 and 2^300 in a 4x4: squared norms beyond 2^+-225) give 0, leaving the
  // decision to the exact rcond.
  EXPECT_EQ(bound_of(Eigen::MatrixXd::Zero(3, 3)), 0);
  Eigen::MatrixXd with_inf = Eigen::MatrixXd::Identity(2, 2);
  with_inf(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(bound_of(with_inf), 0);
  EXPECT_EQ(bound_of(Eigen::MatrixXd::Identity(4, 4) * std::ldexp(1.0, -300)), 0);
  EXPECT_EQ(bound_of(Eigen::MatrixXd::Identity(4, 4) * std::ldexp(1.0, 300)), 0);
  EXPECT_GT(bound_of(Eigen::MatrixXd::Identity(4, 4) * std::ldexp(1.0, 100)), 0.2);
  // The block still decides at those scales, by the exact rcond: I * 2^-300 is regular.
  BlockHarness h(registry(), "Product", {{"ops", "/*"}, {"multiplication", "matrix"}}, {{4, 4}, {4, 1}});
  h.set_input(0, Eigen::MatrixXd::Identity(4, 4) * std::ldexp(1.0, -300));
  h.set_input(1, Eigen::VectorXd::Ones(4));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::VectorXd::Constant(4, std::ldexp(1.0, 300))));
}

TEST(Regularity, BoundClearsTheThresholdForWellConditionedMatrices) {
  // The point of the bound: the usual case needs no inverse. Condition 100 or better, n <= 6.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 6;
    const Eigen::MatrixXd a = with_condition(n, 100, rng);
    EXPECT_GE(bound_of(a), kClearlyRegular) << a;
  }
}

// diag(I, [[1, 1], [1, 1 + d]]) of size n: rcond about d / 4.
Eigen::MatrixXd nearly_singular(int n, double d) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
  a.bottomRightCorner(2, 2) << 1, 1, 1, 1 + d;
  return a;
}

TEST(Regularity, ProductDecidesNearEpsOnTheFixedAndTheGeneralPath) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double ill = 1.0 / 1024 / 1024 / 1024 / 32;  // 2^-35: rcond ~ 7e-12, below 1e-6 but regular
  for (int n : {4, 7}) {  // "/*" with a vector: 4x4 takes the fixed-size solve, 7x7 the general LU
    BlockHarness h(registry(), "Product", {{"ops", "/*"}, {"multiplication", "matrix"}}, {{n, n}, {n, 1}});
    h.set_input(1, Eigen::VectorXd::Ones(n));
    ASSERT_LT(exact_rcond(nearly_singular(n, 2 * eps)), eps);
    h.set_input(0, nearly_singular(n, 2 * eps));
    EXPECT_THROW(h.output(), Error) << "n = " << n;
    ASSERT_LT(bound_of(nearly_singular(n, ill)), kClearlyRegular);
    h.set_input(0, nearly_singular(n, ill));
    Eigen::VectorXd expected = Eigen::VectorXd::Ones(n);
    expected(n - 2) = 1;  // [[1,1],[1,1+d]] x = [1,1]: x = [1, 0]
    expected(n - 1) = 0;
    EXPECT_LT((h.output() - expected).cwiseAbs().maxCoeff(), 1e-20) << "n = " << n;
    // And a well-conditioned matrix, which the bound alone settles.
    h.set_input(0, nearly_singular(n, 1.0));
    expected(n - 2) = 1;
    EXPECT_EQ(h.output(), Eigen::MatrixXd(expected)) << "n = " << n;
  }
}
