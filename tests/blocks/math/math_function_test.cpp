#include "blocks/math/math_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::registry;
Eigen::MatrixXd apply(const std::string& function, std::initializer_list<double> values) {
  Eigen::MatrixXd u(values.size(), 1);
  int i = 0;
  for (double v : values) u(i++, 0) = v;
  BlockHarness h(registry(), "MathFunction", {{"function", function}}, {Size::of(u)});
  h.set_input(0, u);
  return h.output();
}
using blockrun::test::inf;
}  // namespace

TEST(MathFunction, Abs) {
  const auto y = apply("abs", {-2.5, 0, 3});
  EXPECT_EQ(y(0), 2.5);
  EXPECT_EQ(y(1), 0);
  EXPECT_EQ(y(2), 3);
}

TEST(MathFunction, SqrtOfANegativeIsNan) {
  const auto y = apply("sqrt", {9, 2, -1});
  EXPECT_EQ(y(0), 3);
  EXPECT_DOUBLE_EQ(y(1), 1.4142135623730951);
  EXPECT_TRUE(std::isnan(y(2)));
}

TEST(MathFunction, Exp) {
  const auto y = apply("exp", {0, 1, -inf});
  EXPECT_EQ(y(0), 1);
  EXPECT_DOUBLE_EQ(y(1), 2.718281828459045);
  EXPECT_EQ(y(2), 0);
}

TEST(MathFunction, LogOfZeroIsMinusInfAndOfANegativeNan) {
  const auto y = apply("log", {1, std::exp(2.0), 0, -1});
  EXPECT_EQ(y(0), 0);
  EXPECT_DOUBLE_EQ(y(1), 2);
  EXPECT_EQ(y(2), -inf);
  EXPECT_TRUE(std::isnan(y(3)));
}

TEST(MathFunction, Trigonometry) {
  const auto s = apply("sin", {0, M_PI / 2, M_PI / 6});
  EXPECT_EQ(s(0), 0);
  EXPECT_DOUBLE_EQ(s(1), 1);
  EXPECT_DOUBLE_EQ(s(2), 0.5);
  const auto c = apply("cos", {0, M_PI / 3});
  EXPECT_EQ(c(0), 1);
  EXPECT_DOUBLE_EQ(c(1), 0.5);
  const auto t = apply("tan", {0, M_PI / 4, -M_PI / 4});
  EXPECT_EQ(t(0), 0);
  EXPECT_DOUBLE_EQ(t(1), 1);
  EXPECT_DOUBLE_EQ(t(2), -1);
}

TEST(MathFunction, Square) {
  const auto y = apply("square", {-3, 0.5, 1e200});
  EXPECT_EQ(y(0), 9);
  EXPECT_EQ(y(1), 0.25);
  EXPECT_EQ(y(2), inf);  // overflow is IEEE's inf
}

TEST(MathFunction, ReciprocalOfZeroIsInf) {
  const auto y = apply("reciprocal", {4, -0.5, 0, -0.0});
  EXPECT_EQ(y(0), 0.25);
  EXPECT_EQ(y(1), -2);
  EXPECT_EQ(y(2), inf);
  EXPECT_EQ(y(3), -inf);
}

TEST(MathFunction, KeepsTheInputsSizeAndDefaultsToExp) {
  BlockHarness h(registry(), "MathFunction", Json::object(), {{2, 3}});
  EXPECT_EQ(h.output_size(), (Size{2, 3}));
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(2, 3);
  u(1, 2) = 1;
  h.set_input(0, u);
  const auto y = h.output();
  EXPECT_EQ(y(0, 0), 1);
  EXPECT_DOUBLE_EQ(y(1, 2), std::exp(1.0));
}

TEST(MathFunction, UnknownFunctionIsRefusedWithTheNearestName) {
  try {
    BlockHarness h(registry(), "MathFunction", {{"function", "sqr"}}, {{1, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "function");
    EXPECT_NE(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}
