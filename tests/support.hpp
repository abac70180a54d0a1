// Small helpers shared by the test programs: constants, column vectors, exact and near
// comparisons of matrices. (Each test file once had its own copies; the unity build, which
// compiles several test files as one, needs each name defined once.)
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>

namespace blockrun::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();

// A column vector (n x 1 matrix) from its elements.
inline Eigen::MatrixXd col(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}
inline Eigen::VectorXd vec(std::initializer_list<double> values) { return col(values); }
inline Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// Same size, and every element equal to within 4 ulps (EXPECT_DOUBLE_EQ).
inline void expect_equal(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) EXPECT_DOUBLE_EQ(actual(i), expected(i)) << what << " element " << i;
}

}  // namespace blockrun::test
