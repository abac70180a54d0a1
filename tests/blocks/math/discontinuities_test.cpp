// MinMax, DeadZone, Quantizer, RateLimiter, Relay (docs/diagram-format.md#48-simulinks-common-blocks): hand-worked values, the edge
// cases (Quantizer halves, Relay at its switch points, DeadZone edges) and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/blocks/common_test_support.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;
using namespace blockrun::test;

namespace {
using blockrun::test::kNaN;
}

TEST(MinMax, OneInputIsOverItsElements) {
  BlockHarness lo(registry(), "MinMax", Json::object(), {{2, 2}});
  EXPECT_EQ(lo.output_size(), (Size{1, 1}));
  Eigen::MatrixXd u(2, 2);
  u << 3, -1, 7, 2;
  lo.set_input(0, u);
  EXPECT_EQ(lo.output(), scalar(-1));
  BlockHarness hi(registry(), "MinMax", {{"function", "max"}}, {{2, 2}});
  hi.set_input(0, u);
  EXPECT_EQ(hi.output(), scalar(7));
}

TEST(MinMax, SeveralInputsElementByElementWithExpansionAndNaN) {
  BlockHarness h(registry(), "MinMax", {{"function", "max"}, {"inputs", 3}}, {{3, 1}, {1, 1}, {3, 1}});
  h.set_input(0, col({1, 5, kNaN}));
  h.set_input(1, scalar(2));
  h.set_input(2, col({0, 6, 1}));
  const Eigen::MatrixXd y = h.output();
  EXPECT_EQ(y(0), 2);
  EXPECT_EQ(y(1), 6);
  EXPECT_TRUE(std::isnan(y(2)));
}

TEST(DeadZone, ZeroInsideAndShiftedOutside) {
  BlockHarness h(registry(), "DeadZone", {{"start", -1}, {"end", 2}}, {{7, 1}});
  h.set_input(0, col({-3, -1, -0.5, 0, 2, 2.5, 10}));
  EXPECT_EQ(h.output(), col({-2, 0, 0, 0, 0, 0.5, 8}));
  BlockHarness d(registry(), "DeadZone", Json::object(), {{2, 1}});  // [-0.5, 0.5]
  d.set_input(0, col({0.75, -0.75}));
  EXPECT_EQ(d.output(), col({0.25, -0.25}));
}

TEST(DeadZone, RefusesStartAboveEnd) {
  const std::string m = text(refusal("DeadZone", {{"start", 1}, {"end", 0}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'start'"), std::string::npos) << m;
  EXPECT_NE(m.find("greater than 'end' (1 > 0)"), std::string::npos) << m;
}

TEST(Quantizer, HalvesGoAwayFromZero) {
  BlockHarness h(registry(), "Quantizer", Json::object(), {{8, 1}});  // q = 0.5
  h.set_input(0, col({0.25, -0.25, 0.75, -0.75, 0.2, 0.3, 1.0, -1.3}));
  EXPECT_EQ(h.output(), col({0.5, -0.5, 1.0, -1.0, 0, 0.5, 1.0, -1.5}));
  BlockHarness ten(registry(), "Quantizer", {{"interval", 10}}, {{3, 1}});
  ten.set_input(0, col({15, -25, 14.999}));
  EXPECT_EQ(ten.output(), col({20, -30, 10}));
}

TEST(Quantizer, RefusesIntervalZero) {
  const std::string m = text(refusal("Quantizer", {{"interval", 0}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'interval'"), std::string::npos) << m;
  EXPECT_NE(m.find("must be > 0"), std::string::npos) << m;
  EXPECT_NE(text(refusal("Quantizer", {{"interval", -1}}, {{1, 1}})).find("must be > 0"), std::string::npos);
}

TEST(RateLimiter, RisesAndFallsAtMostItsRatesPerPeriod) {
  // T = 0.5, R = 2 (1 per step), F = -4 (-2 per step), y_{-1} = 0.
  BlockHarness h(registry(), "RateLimiter", {{"rising", 2}, {"falling", -4}}, {{1, 1}}, 0.5);
  const double u[] = {5, 5, 2.5, -10, -10, 0.1};
  const double y[] = {1, 2, 2.5, 0.5, -1.5, -1.5 + 1};
  for (int k = 0; k < 6; ++k) {
    h.set_input(0, scalar(u[k]));
    EXPECT_DOUBLE_EQ(h.step()(0), y[k]) << "k = " << k;
  }
}

TEST(RateLimiter, VectorWithAnInitialAndItsRefusals) {
  BlockHarness h(registry(), "RateLimiter", {{"initial", {1, -1}}}, {{2, 1}}, 0.25);
  h.set_input(0, col({1.1, -3}));
  EXPECT_EQ(h.step(), col({1.1, -1.25}));
  EXPECT_NE(text(refusal("RateLimiter", {{"falling", 1}}, {{1, 1}})).find("did you mean -1?"), std::string::npos);
  EXPECT_NE(text(refusal("RateLimiter", {{"rising", -1}}, {{1, 1}})).find("must be >= 0"), std::string::npos);
  EXPECT_NE(text(refusal("RateLimiter", {{"initial", {1, 2, 3}}}, {{2, 1}})).find("'initial' is 3x1"), std::string::npos);
}

TEST(Relay, SwitchesExactlyAtItsPointsAndHoldsBetween) {
  // on at u >= 1, off at u <= -1; on 5, off -5.
  BlockHarness h(registry(), "Relay", {{"on_point", 1}, {"off_point", -1}, {"on_value", 5}, {"off_value", -5}},
                 {{1, 1}});
  const double u[] = {0, 0.999, 1, 0, -0.999, -1, 0, 2, kNaN, -2};
  const double y[] = {-5, -5, 5, 5, 5, -5, -5, 5, 5, -5};
  for (int k = 0; k < 10; ++k) {
    h.set_input(0, scalar(u[k]));
    EXPECT_EQ(h.step()(0), y[k]) << "k = " << k << ", u = " << u[k];
  }
}

TEST(Relay, OnIsTestedFirstWhenThePointsMeetAndInitialOn) {
  BlockHarness same(registry(), "Relay", {{"on_point", 0}, {"off_point", 0}}, {{1, 1}});
  same.set_input(0, scalar(0));
  EXPECT_EQ(same.step(), scalar(1));
  BlockHarness on(registry(), "Relay", {{"initial", "on"}}, {{2, 1}});  // [0, 1] hysteresis
  EXPECT_EQ(on.out(0), col({1, 1}));  // before the first hit: the initial state's value
  on.set_input(0, col({0.5, 0}));
  EXPECT_EQ(on.step(), col({1, 0}));
  on.set_input(0, col({0.5, 0.5}));
  EXPECT_EQ(on.step(), col({1, 0}));
}

TEST(Relay, RefusesOnPointBelowOffPoint) {
  const std::string m = text(refusal("Relay", {{"on_point", 0}, {"off_point", 1}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'on_point'"), std::string::npos) << m;
  EXPECT_NE(m.find("less than 'off_point' (0 < 1)"), std::string::npos) << m;
}
