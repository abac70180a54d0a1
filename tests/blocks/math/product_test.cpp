#include "blocks/math/product.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::registry;
Eigen::MatrixXd mat(int rows, int cols, std::initializer_list<double> row_major) {
  Eigen::MatrixXd m(rows, cols);
  auto it = row_major.begin();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = *it++;
  return m;
}
void expect_close(const Eigen::MatrixXd& got, const Eigen::MatrixXd& expected, double tol = 1e-14) {
  ASSERT_EQ(got.rows(), expected.rows());
  ASSERT_EQ(got.cols(), expected.cols());
  for (Eigen::Index i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got.data()[i], expected.data()[i], tol) << "element " << i << "\ngot\n" << got << "\nexpected\n" << expected;
}
Error product_refusal(const Json& params, std::vector<Size> sizes) {
  try {
    BlockHarness h(registry(), "Product", params, std::move(sizes));
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "not refused";
  return Error("(not refused)");
}
// A = [[2,1],[1,3]]: det 5, inv(A) = [[3,-1],[-1,2]]/5 = [[0.6,-0.2],[-0.2,0.4]].
const Eigen::MatrixXd A = mat(2, 2, {2, 1, 1, 3});
const Eigen::MatrixXd B = mat(2, 2, {1, 2, 3, 4});
const Eigen::MatrixXd singular = mat(2, 2, {1, 2, 2, 4});
const Json matrix_ops(const char* ops) { return {{"ops", ops}, {"multiplication", "matrix"}}; }
}  // namespace

// ---- element-wise

TEST(Product, ElementwiseMultipliesByDefault) {
  BlockHarness h(registry(), "Product", Json::object(), {{3, 1}, {3, 1}});
  h.set_input(0, Eigen::Vector3d(1, 2, 3));
  h.set_input(1, Eigen::Vector3d(4, -5, 6));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector3d(4, -10, 18)));
}

TEST(Product, ElementwiseDivides) {
  BlockHarness h(registry(), "Product", {{"ops", "*/"}}, {{3, 1}, {3, 1}});
  h.set_input(0, Eigen::Vector3d(1, 2, 3));
  h.set_input(1, Eigen::Vector3d(2, 4, 8));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector3d(0.5, 0.5, 0.375)));
}

TEST(Product, ElementwiseScalarExpansionOnEitherSide) {
  BlockHarness lead(registry(), "Product", {{"ops", "/*"}}, {{1, 1}, {3, 1}});
  EXPECT_EQ(lead.output_size(), (Size{3, 1}));
  lead.set_input(0, Eigen::MatrixXd::Constant(1, 1, 2));
  lead.set_input(1, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(lead.output(), Eigen::MatrixXd(Eigen::Vector3d(0.5, 1, 1.5)));

  BlockHarness trail(registry(), "Product", {{"ops", "*/*"}}, {{3, 1}, {1, 1}, {3, 1}});
  trail.set_input(0, Eigen::Vector3d(1, 2, 3));
  trail.set_input(1, Eigen::MatrixXd::Constant(1, 1, 4));
  trail.set_input(2, Eigen::Vector3d(2, 2, -4));
  EXPECT_EQ(trail.output(), Eigen::MatrixXd(Eigen::Vector3d(0.5, 1, -3)));
}

TEST(Product, ElementwiseDivisionByZeroIsIeeeNotAnError) {
  BlockHarness h(registry(), "Product", {{"ops", "*/"}}, {{2, 1}, {2, 1}});
  h.set_input(0, Eigen::Vector2d(1, 0));
  h.set_input(1, Eigen::Vector2d(0, 0));
  const Eigen::MatrixXd y = h.output();
  EXPECT_EQ(y(0, 0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(y(1, 0)));
}

TEST(Product, ElementwiseSingleInputMultipliesItsElements) {
  BlockHarness times(registry(), "Product", {{"ops", "*"}}, {{3, 1}});
  EXPECT_EQ(times.output_size(), (Size{1, 1}));
  times.set_input(0, Eigen::Vector3d(2, 3, 4));
  EXPECT_EQ(times.output()(0, 0), 24);

  BlockHarness over(registry(), "Product", {{"ops", "/"}}, {{2, 2}});
  EXPECT_EQ(over.output_size(), (Size{1, 1}));
  over.set_input(0, mat(2, 2, {1, 2, 4, 0.5}));
  EXPECT_EQ(over.output()(0, 0), 0.25);
}

TEST(Product, ElementwiseSizeMismatchNamesPortsAndSizes) {
  const Error e = product_refusal({{"ops", "**"}}, {{3, 1}, {2, 1}});
  EXPECT_EQ(e.where().port, "in2") << e.what();
  const std::string what = e.what();
  EXPECT_NE(what.find("2x1"), std::string::npos) << what;
  EXPECT_NE(what.find("3x1"), std::string::npos) << what;
  EXPECT_NE(what.find("in1"), std::string::npos) << what;
}

TEST(Product, BadOpsAreRefusedWithWhatWasMeant) {
  Error e = product_refusal({{"ops", "*x"}}, {{1, 1}, {1, 1}});
  EXPECT_EQ(e.where().parameter, "ops");
  EXPECT_NE(std::string(e.what()).find("\"**\""), std::string::npos) << e.what();
  e = product_refusal({{"ops", "+-"}}, {{1, 1}, {1, 1}});
  EXPECT_NE(std::string(e.what()).find("Sum"), std::string::npos) << e.what();
  e = product_refusal({{"ops", ""}}, {});
  EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  e = product_refusal({{"ops", "**"}, {"multiplication", "matrixx"}}, {{1, 1}, {1, 1}});
  EXPECT_NE(std::string(e.what()).find("matrix"), std::string::npos) << e.what();
}

// ---- matrix mode

TEST(Product, MatrixModeMultipliesInOrder) {
  BlockHarness h(registry(), "Product", matrix_ops("**"), {{2, 2}, {2, 2}});
  h.set_input(0, A);
  h.set_input(1, B);
  expect_close(h.output(), mat(2, 2, {5, 8, 10, 14}), 0);
}

TEST(Product, MatrixModeChainsNonSquareSizes) {
  BlockHarness h(registry(), "Product", matrix_ops("***"), {{1, 2}, {2, 3}, {3, 1}});
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  h.set_input(0, mat(1, 2, {1, 2}));
  h.set_input(1, mat(2, 3, {1, 0, 2, 0, 1, 1}));
  h.set_input(2, mat(3, 1, {1, 1, 1}));
  EXPECT_EQ(h.output()(0, 0), 7);  // [1 2 4] * [1;1;1]
}

TEST(Product, MatrixLeadingDivideSolves) {
  // inv(A) * B = [[0.6,-0.2],[-0.2,0.4]] * [[1,2],[3,4]] = [[0, 0.4],[1, 1.2]]
  BlockHarness h(registry(), "Product", matrix_ops("/*"), {{2, 2}, {2, 2}});
  h.set_input(0, A);
  h.set_input(1, B);
  expect_close(h.output(), mat(2, 2, {0, 0.4, 1, 1.2}));

  BlockHarness v(registry(), "Product", matrix_ops("/*"), {{2, 2}, {2, 1}});
  EXPECT_EQ(v.output_size(), (Size{2, 1}));
  v.set_input(0, A);
  v.set_input(1, Eigen::Vector2d(1, 2));
  expect_close(v.output(), Eigen::Vector2d(0.2, 0.6));
}

TEST(Product, MatrixTrailingDivideSolvesOnTheTranspose) {
  // B * inv(A) = [[1,2],[3,4]] * [[0.6,-0.2],[-0.2,0.4]] = [[0.2, 0.6],[1, 1]]
  BlockHarness h(registry(), "Product", matrix_ops("*/"), {{2, 2}, {2, 2}});
  h.set_input(0, B);
  h.set_input(1, A);
  expect_close(h.output(), mat(2, 2, {0.2, 0.6, 1, 1}));

  BlockHarness row(registry(), "Product", matrix_ops("*/"), {{1, 2}, {2, 2}});
  row.set_input(0, mat(1, 2, {1, 2}));
  row.set_input(1, A);
  expect_close(row.output(), mat(1, 2, {0.2, 0.6}));  // [1 2] * inv(A)
}

TEST(Product, MatrixDivideInTheMiddle) {
  // B * inv(A) * [1; 1] = [[0.2,0.6],[1,1]] * [1;1] = [0.8; 2]
  BlockHarness h(registry(), "Product", matrix_ops("*/*"), {{2, 2}, {2, 2}, {2, 1}});
  h.set_input(0, B);
  h.set_input(1, A);
  h.set_input(2, Eigen::Vector2d(1, 1));
  expect_close(h.output(), Eigen::Vector2d(0.8, 2));
}

TEST(Product, MatrixTwoInversesInARow) {
  // inv(A) * inv(B) = inv(B*A) = inv([[4,7],[10,15]]) = [[-1.5,0.7],[1,-0.4]]
  BlockHarness h(registry(), "Product", matrix_ops("//"), {{2, 2}, {2, 2}});
  h.set_input(0, A);
  h.set_input(1, B);
  expect_close(h.output(), mat(2, 2, {-1.5, 0.7, 1, -0.4}));
}

TEST(Product, MatrixSingleInput) {
  BlockHarness pass(registry(), "Product", matrix_ops("*"), {{2, 3}});
  EXPECT_EQ(pass.output_size(), (Size{2, 3}));
  const Eigen::MatrixXd m = mat(2, 3, {1, 2, 3, 4, 5, 6});
  pass.set_input(0, m);
  EXPECT_EQ(pass.output(), m);

  BlockHarness inverse(registry(), "Product", matrix_ops("/"), {{2, 2}});
  EXPECT_EQ(inverse.output_size(), (Size{2, 2}));
  inverse.set_input(0, A);
  expect_close(inverse.output(), mat(2, 2, {0.6, -0.2, -0.2, 0.4}));
}

TEST(Product, MatrixSingularStopsTheRunNamingBlockStepAndTime) {
  BlockHarness h(registry(), "Product", matrix_ops("/*"), {{2, 2}, {2, 1}}, 0.01, 0.01);
  h.set_input(0, A);
  h.set_input(1, Eigen::Vector2d(1, 2));
  h.step();
  h.step();
  h.set_input(0, singular);
  try {
    h.output();
    FAIL() << "a singular matrix did not stop the run";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::RunFailed);
    EXPECT_EQ(e.where().block, "test");
    const std::string what = e.what();
    EXPECT_NE(what.find("'in1'"), std::string::npos) << what;
    EXPECT_NE(what.find("singular"), std::string::npos) << what;
    EXPECT_NE(what.find("step 2"), std::string::npos) << what;
    EXPECT_NE(what.find("t = 0.02"), std::string::npos) << what;
  }
}

TEST(Product, MatrixSingularInTrailingPositionNamesThatInput) {
  BlockHarness h(registry(), "Product", matrix_ops("*/"), {{2, 2}, {2, 2}});
  h.set_input(0, B);
  h.set_input(1, singular);
  try {
    h.output();
    FAIL() << "a singular matrix did not stop the run";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::RunFailed);
    EXPECT_NE(std::string(e.what()).find("'in2'"), std::string::npos) << e.what();
  }
}

TEST(Product, SingularToWorkingPrecisionByConditionNumber) {
  // [[1,1],[1,1+2eps]] has no zero pivot, but rcond ~ eps/2 < eps: singular.
  const double d = 2 * std::numeric_limits<double>::epsilon();
  BlockHarness h(registry(), "Product", matrix_ops("/"), {{2, 2}});
  h.set_input(0, mat(2, 2, {1, 1, 1, 1 + d}));
  EXPECT_THROW(h.output(), Error);
  // ... while rcond ~ 2.5e-11 is ill-conditioned but regular: inv = [[1+d,-1],[-1,1]]/d.
  const double ok = 1.0 / 1024 / 1024 / 1024 / 32;  // 2^-35, so 1+ok is exact
  h.set_input(0, mat(2, 2, {1, 1, 1, 1 + ok}));
  expect_close(h.output() * ok, mat(2, 2, {1 + ok, -1, -1, 1}), 1e-9);
}

TEST(Product, MatrixSizesMustChain) {
  const Error e = product_refusal(matrix_ops("**"), {{2, 3}, {2, 2}});
  EXPECT_EQ(e.where().port, "in2") << e.what();
  const std::string what = e.what();
  EXPECT_NE(what.find("2x2"), std::string::npos) << what;
  EXPECT_NE(what.find("2x3"), std::string::npos) << what;
  EXPECT_NE(what.find("in1"), std::string::npos) << what;

  const Error later = product_refusal(matrix_ops("*/*"), {{2, 2}, {2, 2}, {3, 1}});
  EXPECT_EQ(later.where().port, "in3") << later.what();
  EXPECT_NE(std::string(later.what()).find("in1*inv(in2)"), std::string::npos) << later.what();
}

TEST(Product, MatrixDivideNeedsASquareInput) {
  const Error e = product_refusal(matrix_ops("/*"), {{2, 3}, {3, 1}});
  EXPECT_EQ(e.where().port, "in1") << e.what();
  EXPECT_NE(std::string(e.what()).find("2x3"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("square"), std::string::npos) << e.what();
}

TEST(Product, MatrixDivideWithRowPivoting) {
  // B = [[1,2],[3,4]] needs a row swap; inv(B) = [[-2,1],[1.5,-0.5]].
  BlockHarness trail(registry(), "Product", matrix_ops("*/"), {{2, 2}, {2, 2}});
  trail.set_input(0, A);
  trail.set_input(1, B);
  expect_close(trail.output(), mat(2, 2, {-2.5, 1.5, 2.5, -0.5}));  // A * inv(B)

  BlockHarness lead(registry(), "Product", matrix_ops("/*"), {{2, 2}, {2, 2}});
  lead.set_input(0, B);
  lead.set_input(1, A);
  expect_close(lead.output(), mat(2, 2, {-3, 1, 2.5, 0}));  // inv(B) * A
}

TEST(Product, MatrixTrailingDivideMatchesTheInverseOnARectangularLeftFactor) {
  // [1 2 3; 0 1 4] * inv(C), C = [[0,1,2],[1,0,3],[4,-3,8]] (pivots on row 3 first):
  // inv(C) = [[-4.5,7,-1.5],[-2,4,-1],[1.5,-2,0.5]]  (det C = -2)
  const Eigen::MatrixXd c = mat(3, 3, {0, 1, 2, 1, 0, 3, 4, -3, 8});
  const Eigen::MatrixXd inv_c = mat(3, 3, {-4.5, 7, -1.5, -2, 4, -1, 1.5, -2, 0.5});
  ASSERT_LT((c * inv_c - Eigen::MatrixXd::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::MatrixXd left = mat(2, 3, {1, 2, 3, 0, 1, 4});
  BlockHarness h(registry(), "Product", matrix_ops("*/"), {{2, 3}, {3, 3}});
  EXPECT_EQ(h.output_size(), (Size{2, 3}));
  h.set_input(0, left);
  h.set_input(1, c);
  expect_close(h.output(), left * inv_c, 1e-13);
}

// The fixed-size path of "/*" (a square in1 up to 6x6 and a vector in2) writes Eigen's
// PartialPivLU and its solve out by hand: its result must be Eigen's, bit for bit, whatever the
// pivoting (ties between candidate pivots included: small integers make many).
namespace {
template <int N>
void expect_solve_bits_as_eigen(std::mt19937& random, int* compared) {
  std::uniform_int_distribution<int> small(-2, 2);
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  BlockHarness h(registry(), "Product", matrix_ops("/*"), {{N, N}, {N, 1}});
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, N, N> a;
    Eigen::Matrix<double, N, 1> b;
    for (int i = 0; i < N * N; ++i) a.data()[i] = trial % 2 ? small(random) : real(random) * std::pow(10.0, small(random));
    for (int i = 0; i < N; ++i) b(i) = real(random);
    const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>> lu(a);
    const Eigen::Matrix<double, N, 1> expected = lu.solve(b);
    h.set_input(0, a);
    h.set_input(1, b);
    Eigen::MatrixXd got;
    try {
      got = h.output();
    } catch (const Error&) {
      continue;  // singular to working precision: refused, as tested above
    }
    ++*compared;
    for (int i = 0; i < N; ++i)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(got(i, 0)), std::bit_cast<std::uint64_t>(expected(i)))
          << N << "x" << N << ", trial " << trial << ", element " << i << ": " << got(i, 0) << " against " << expected(i);
  }
}
}  // namespace

TEST(Product, MatrixVectorSolveIsEigensPartialPivLuBitForBit) {
  std::mt19937 random(26);
  int compared = 0;
  expect_solve_bits_as_eigen<1>(random, &compared);
  expect_solve_bits_as_eigen<2>(random, &compared);
  expect_solve_bits_as_eigen<3>(random, &compared);
  expect_solve_bits_as_eigen<4>(random, &compared);
  expect_solve_bits_as_eigen<5>(random, &compared);
  expect_solve_bits_as_eigen<6>(random, &compared);
  EXPECT_GT(compared, 900);  // of 1200: most are regular
}
