// Constant, Clock, Step, Sine, Ramp: values at hand-picked times, and the vector rules.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::col;
void expect_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, const std::string& what,
                 double tol = 0) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    if (tol == 0)
      EXPECT_DOUBLE_EQ(actual(i), expected(i)) << what << " element " << i;
    else
      EXPECT_NEAR(actual(i), expected(i), tol) << what << " element " << i;
  }
}
}  // namespace

TEST(Constant, OutputsItsValueWithItsSize) {
  BlockHarness h(standard_registry(), "Constant", {{"value", {{1, 2, 3}, {4, 5, 6}}}}, {});
  EXPECT_EQ(h.output_size(), (Size{2, 3}));
  Eigen::MatrixXd expected(2, 3);
  expected << 1, 2, 3, 4, 5, 6;
  expect_near(h.step(), expected, "k=0");
  expect_near(h.step(), expected, "k=1");
}

TEST(Constant, ValueIsRequired) {
  EXPECT_THROW(BlockHarness(standard_registry(), "Constant", Json::object(), {}), Error);
}

TEST(Clock, OutputsTk) {
  BlockHarness h(standard_registry(), "Clock", Json::object(), {}, 0.25);
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(h.step()(0, 0), 0.25 * k) << "k=" << k;
}

TEST(Step, ScalarDefaultsStepFromZeroToOneAtOneSecond) {
  BlockHarness h(standard_registry(), "Step", Json::object(), {}, 0.5);
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 0);  // t = 0
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 0);  // t = 0.5
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 1);  // t = 1: t >= time
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 1);
}

TEST(Step, VectorParametersStepElementByElementAndScalarsBroadcast) {
  BlockHarness h(standard_registry(), "Step", {{"time", {1, 2}}, {"before", -1}, {"after", {5, 6}}}, {}, 1.0);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  expect_near(h.step(), col({-1, -1}), "t=0");
  expect_near(h.step(), col({5, -1}), "t=1");
  expect_near(h.step(), col({5, 6}), "t=2");
}

TEST(Step, VectorsOfDifferentSizesAreRefused) {
  try {
    BlockHarness h(standard_registry(), "Step", {{"time", {1, 2}}, {"after", {1, 2, 3}}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "after");
    EXPECT_NE(e.message().find("'time'"), std::string::npos) << e.what();
  }
}

TEST(Sine, BiasPlusAmplitudeTimesSine) {
  // dt = pi/4: t = 0, pi/4, pi/2.
  BlockHarness h(standard_registry(), "Sine",
                 {{"amplitude", {1, 2}}, {"frequency", 2}, {"phase", {0, "pi/2"}}, {"bias", 1}}, {}, M_PI / 4);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  expect_near(h.step(), col({1, 3}), "t=0", 1e-12);        // [1 + sin 0, 1 + 2 sin(pi/2)]
  expect_near(h.step(), col({2, 1}), "t=pi/4", 1e-12);     // [1 + sin(pi/2), 1 + 2 sin(pi)]
  expect_near(h.step(), col({1, -1}), "t=pi/2", 1e-12);    // [1 + sin(pi), 1 + 2 sin(3pi/2)]
}

TEST(Sine, DefaultsAreTheUnitSine) {
  BlockHarness h(standard_registry(), "Sine", Json::object(), {}, 0.5);
  h.step();
  EXPECT_NEAR(h.step()(0, 0), 0.479425538604203, 1e-15);  // sin(0.5)
}

TEST(Sine, VectorsOfDifferentSizesAreRefused) {
  EXPECT_THROW(BlockHarness(standard_registry(), "Sine", {{"amplitude", {1, 2}}, {"bias", {1, 2, 3}}}, {}), Error);
}

TEST(Ramp, InitialBeforeStartThenSlope) {
  BlockHarness h(standard_registry(), "Ramp", {{"slope", {1, -2}}, {"start", {0, 1}}, {"initial", 3}}, {}, 0.5);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  expect_near(h.step(), col({3, 3}), "t=0");
  expect_near(h.step(), col({3.5, 3}), "t=0.5");
  expect_near(h.step(), col({4, 3}), "t=1");
  expect_near(h.step(), col({4.5, 2}), "t=1.5");
  expect_near(h.step(), col({5, 1}), "t=2");
}

TEST(Ramp, ScalarDefaultsGiveT) {
  BlockHarness h(standard_registry(), "Ramp", Json::object(), {}, 0.25);
  h.step();
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 0.25);
}

TEST(Ramp, VectorsOfDifferentSizesAreRefused) {
  try {
    BlockHarness h(standard_registry(), "Ramp", {{"slope", {1, 2, 3}}, {"start", {0, 1}}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "start");
  }
}
