#include "blocks/math/saturation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::inf;
using blockrun::test::registry;
using blockrun::test::col;
Error saturation_refusal(const Json& params, std::vector<Size> sizes) {
  try {
    BlockHarness h(registry(), "Saturation", params, std::move(sizes));
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << params.dump() << ": not refused";
  return Error("(not refused)");
}
}  // namespace

TEST(Saturation, ScalarLimitsClampEveryElement) {
  BlockHarness h(registry(), "Saturation", {{"lower", -1}, {"upper", 2}}, {{2, 2}});
  EXPECT_EQ(h.output_size(), (Size{2, 2}));
  Eigen::MatrixXd u(2, 2);
  u << -3, 0.5, 2, 5;
  h.set_input(0, u);
  Eigen::MatrixXd expected(2, 2);
  expected << -1, 0.5, 2, 2;
  EXPECT_EQ(h.output(), expected);
}

TEST(Saturation, ALimitLeftOutIsNoLimit) {
  BlockHarness upper(registry(), "Saturation", {{"upper", 1}}, {{3, 1}});
  upper.set_input(0, col({-1e300, 0.5, 3}));
  EXPECT_EQ(upper.output(), col({-1e300, 0.5, 1}));

  BlockHarness lower(registry(), "Saturation", {{"lower", 0}}, {{2, 1}});
  lower.set_input(0, col({-2, 1e300}));
  EXPECT_EQ(lower.output(), col({0, 1e300}));

  BlockHarness none(registry(), "Saturation", Json::object(), {{2, 1}});
  none.set_input(0, col({-inf, 4}));
  EXPECT_EQ(none.output(), col({-inf, 4}));
}

TEST(Saturation, VectorLimitsWithInf) {
  BlockHarness h(registry(), "Saturation", {{"lower", {0, "-inf", 1}}, {"upper", {"inf", 2, "2*pi"}}}, {{3, 1}});
  h.set_input(0, col({-1, -1e300, 7}));
  const Eigen::MatrixXd y = h.output();
  EXPECT_EQ(y(0, 0), 0);
  EXPECT_EQ(y(1, 0), -1e300);
  EXPECT_DOUBLE_EQ(y(2, 0), 2 * M_PI);
  h.set_input(0, col({1e300, 5, 0}));
  EXPECT_EQ(h.output(), col({1e300, 2, 1}));
}

TEST(Saturation, VectorLowerWithScalarUpper) {
  BlockHarness h(registry(), "Saturation", {{"lower", {-1, -2}}, {"upper", 0.5}}, {{2, 1}});
  h.set_input(0, col({-5, 1}));
  EXPECT_EQ(h.output(), col({-1, 0.5}));
}

TEST(Saturation, ScalarInputIsExpandedByVectorLimits) {
  BlockHarness h(registry(), "Saturation", {{"lower", {0, 2}}, {"upper", {1, 3}}}, {{1, 1}});
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  h.set_input(0, col({1.5}));
  EXPECT_EQ(h.output(), col({1, 2}));
}

TEST(Saturation, EqualLimitsAndNanInput) {
  BlockHarness h(registry(), "Saturation", {{"lower", 1}, {"upper", 1}}, {{2, 1}});
  h.set_input(0, col({-4, std::nan("")}));
  const Eigen::MatrixXd y = h.output();
  EXPECT_EQ(y(0, 0), 1);
  EXPECT_TRUE(std::isnan(y(1, 0)));
}

TEST(Saturation, RefusesCrossedAndMismatchedLimits) {
  const Error crossed = saturation_refusal({{"lower", 2}, {"upper", 1}}, {{1, 1}});
  EXPECT_EQ(crossed.where().parameter, "lower") << crossed.what();
  EXPECT_NE(std::string(crossed.what()).find("above upper 1"), std::string::npos) << crossed.what();
  const Error element = saturation_refusal({{"lower", {0, 3}}, {"upper", 2}}, {{2, 1}});
  EXPECT_NE(std::string(element.what()).find("element 2"), std::string::npos) << element.what();
  const Error lengths = saturation_refusal({{"lower", {0, 0}}, {"upper", {1, 1, 1}}}, {{2, 1}});
  EXPECT_EQ(lengths.where().parameter, "upper") << lengths.what();
  const Error plus_inf = saturation_refusal({{"lower", "inf"}}, {{1, 1}});
  EXPECT_NE(std::string(plus_inf.what()).find("-inf"), std::string::npos) << plus_inf.what();
  const Error input = saturation_refusal({{"lower", {0, 0, 0}}}, {{2, 1}});
  EXPECT_EQ(input.where().port, "in") << input.what();
  EXPECT_NE(std::string(input.what()).find("2x1"), std::string::npos) << input.what();
  EXPECT_NE(std::string(input.what()).find("3 elements"), std::string::npos) << input.what();
}

TEST(Saturation, InfIsOnlyForLimitsButAcceptedHere) {
  // The same "inf" that Saturation accepts is refused by a block whose parameter is no limit.
  EXPECT_THROW(BlockHarness(registry(), "Gain", {{"gain", "inf"}}, {{1, 1}}), Error);
  EXPECT_NO_THROW(BlockHarness(registry(), "Saturation", {{"upper", "inf"}}, {{1, 1}}));
}
