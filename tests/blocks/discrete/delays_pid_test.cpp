// Delay, TransportDelay, PID (docs/diagram-format.md#48-simulinks-common-blocks, discrete forms): hand-worked sequences, the ring buffers
// wrapping around, the interpolation between records, the clamping anti-windup, and refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using namespace blockrun::test;

TEST(Delay, OutputsTheInputOfNHitsAgoAndInitialBefore) {
  BlockHarness h(registry(), "Delay", {{"length", 3}, {"initial", -1}}, {{1, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  const double expected[] = {-1, -1, -1, 10, 11, 12, 13, 14, 15, 16};
  for (int k = 0; k < 10; ++k) {
    h.set_input(0, scalar(10 + k));
    EXPECT_EQ(h.step()(0), expected[k]) << "k = " << k;
  }
}

TEST(Delay, LengthOneIsUnitDelayAndAVectorInitialSetsTheSize) {
  BlockHarness d(registry(), "Delay", {{"initial", {1, 2}}}, {{2, 1}});
  BlockHarness u(registry(), "UnitDelay", {{"initial", {1, 2}}}, {{2, 1}});
  for (int k = 0; k < 5; ++k) {
    d.set_input(0, col({1.0 * k, -1.0 * k}));
    u.set_input(0, col({1.0 * k, -1.0 * k}));
    EXPECT_EQ(d.step(), u.step()) << "k = " << k;
  }
  BlockHarness v(registry(), "Delay", {{"length", 2}, {"initial", {1, 2}}}, {{2, 1}});
  v.set_input(0, col({7, 8}));
  EXPECT_EQ(v.step(), col({1, 2}));
  EXPECT_EQ(v.step(), col({1, 2}));
  EXPECT_EQ(v.step(), col({7, 8}));
}

TEST(Delay, RefusesLengthZero) {
  const std::string m = text(refusal("Delay", {{"length", 0}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'length'"), std::string::npos) << m;
  EXPECT_NE(m.find("is 0: a Delay is at least one hit long"), std::string::npos) << m;
  EXPECT_NE(text(refusal("Delay", {{"length", 1.5}}, {{1, 1}})).find("whole number"), std::string::npos);
}

TEST(TransportDelay, AWholeNumberOfStepsIsTheRecordItself) {
  // tau_d = 0.3 with dt = 0.1 (0.3/0.1 = 2.9999999999999996 in doubles: taken as 3 steps).
  BlockHarness h(registry(), "TransportDelay", {{"delay", 0.3}, {"initial", 5}}, {{1, 1}}, 0.1);
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  const double expected[] = {5, 5, 5, 0, 1, 4, 9, 16, 25, 36, 49, 64};
  for (int k = 0; k < 12; ++k) {
    h.set_input(0, scalar(k * k));
    EXPECT_EQ(h.step()(0), expected[k]) << "k = " << k;
  }
}

TEST(TransportDelay, AFractionOfAStepInterpolatesBetweenTheTwoRecords) {
  // tau_d = 1.25 s, T = 0.5: d = 2.5 steps. u_k = 4k (a ramp of 8 per second): y(t) = 8(t - 1.25)
  // from t - tau_d >= 0, i.e. t >= 1.25: at t = 1.5, 2, 2.5 ... y = 2, 6, 10 ...; before, initial 0.
  BlockHarness h(registry(), "TransportDelay", {{"delay", 1.25}}, {{1, 1}}, 0.5);
  for (int k = 0; k < 12; ++k) {
    h.set_input(0, scalar(4.0 * k));
    const double t = 0.5 * k;
    const double expected = t - 1.25 < 0 ? 0 : 8 * (t - 1.25);
    EXPECT_DOUBLE_EQ(h.step()(0), expected) << "k = " << k;
  }
}

TEST(TransportDelay, ExactlyOneStepAndAVector) {
  BlockHarness h(registry(), "TransportDelay", {{"delay", 0.01}, {"initial", {1, 2}}}, {{2, 1}}, 0.01);
  h.set_input(0, col({3, 4}));
  EXPECT_EQ(h.step(), col({1, 2}));
  h.set_input(0, col({5, 6}));
  EXPECT_EQ(h.step(), col({3, 4}));
  EXPECT_EQ(h.step(), col({5, 6}));
}

TEST(TransportDelay, RefusesADelayShorterThanTheStep) {
  const std::string m = text(refusal("TransportDelay", {{"delay", 0.005}}, {{1, 1}}, {.period = 0.01}));
  EXPECT_NE(m.find("'delay' is 0.005 s, shorter than the block's step T = 0.01 s"), std::string::npos) << m;
  EXPECT_NE(text(refusal("TransportDelay", {{"delay", 0}}, {{1, 1}})).find("positive time"), std::string::npos);
  EXPECT_NE(text(refusal("TransportDelay", Json::object(), {{1, 1}})).find("missing parameter 'delay'"),
            std::string::npos);
}

TEST(PID, ProportionalIntegralDerivativeHandWorked) {
  // T = 0.1, P = 2, I = 3, D = 0.5, N = 10: T*N = 1, so z_{k+1} = e_k.
  // k = 0: e = 1, x = 0, z = 0: u = 2 + 0 + 0.5*10*(1 - 0) = 7;   x1 = 0.1, z1 = 1
  // k = 1: e = 1:  u = 2 + 0.3 + 5*(1 - 1) = 2.3;                  x2 = 0.2, z2 = 1
  // k = 2: e = -1: u = -2 + 0.6 + 5*(-1 - 1) = -11.4;              x3 = 0.1, z3 = -1
  // k = 3: e = 0:  u = 0 + 0.3 + 5*(0 + 1) = 5.3
  BlockHarness h(registry(), "PID", {{"P", 2}, {"I", 3}, {"D", 0.5}, {"N", 10}}, {{1, 1}}, 0.1);
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  const double e[] = {1, 1, -1, 0}, u[] = {7, 2.3, -11.4, 5.3};
  for (int k = 0; k < 4; ++k) {
    h.set_input(0, scalar(e[k]));
    EXPECT_NEAR(h.step()(0), u[k], 1e-14) << "k = " << k;
  }
}

TEST(PID, ClampingHoldsTheIntegratorOnlyWhileItWindsUp) {
  // P = 1, I = 10, T = 0.1, upper = 2; initial x_0 = 0.
  // k = 0: e = 3: u_raw = 3 > 2 and I*e > 0: hold.       u = 2, x1 = 0
  // k = 1: e = 1: u_raw = 1 inside: integrate.           u = 1, x2 = 0.1
  // k = 2: e = 1.5: u_raw = 1.5 + 1 = 2.5 > 2: hold.     u = 2, x3 = 0.1
  // k = 3: e = -0.5: u_raw = -0.5 + 1 = 0.5: integrate.  u = 0.5, x4 = 0.05
  // k = 4: e = 0: u_raw = 0.5
  BlockHarness h(registry(), "PID", {{"P", 1}, {"I", 10}, {"upper", 2}}, {{1, 1}}, 0.1);
  const double e[] = {3, 1, 1.5, -0.5, 0}, u[] = {2, 1, 2, 0.5, 0.5};
  for (int k = 0; k < 5; ++k) {
    h.set_input(0, scalar(e[k]));
    EXPECT_NEAR(h.step()(0), u[k], 1e-14) << "k = " << k;
  }
  // Below the lower limit with I*e driving it back in, the integrator runs. P = 0, I = 1,
  // x_0 = -1, lower = -0.99. k = 0: e = 0.2: u_raw = -1 < -0.99 but I*e > 0: u = -0.99, x1 = -0.98.
  // k = 1: e = 0: u_raw = -0.98, inside (a held integrator would give -0.99 again).
  BlockHarness back(registry(), "PID", {{"P", 0}, {"I", 1}, {"lower", -0.99}, {"initial", -1}}, {{1, 1}}, 0.1);
  back.set_input(0, scalar(0.2));
  EXPECT_EQ(back.step(), scalar(-0.99));
  back.set_input(0, scalar(0));
  EXPECT_NEAR(back.step()(0), -0.98, 1e-15);
}

TEST(PID, RefusesSwappedLimitsAndAnUnstableFilter) {
  EXPECT_NE(text(refusal("PID", {{"lower", 1}, {"upper", -1}}, {{1, 1}})).find("may have been swapped"),
            std::string::npos);
  const std::string m = text(refusal("PID", {{"D", 1}, {"N", 100}}, {{1, 1}}, {.period = 0.05}));
  EXPECT_NE(m.find("T*N = 0.05 * 100 = 5 > 2"), std::string::npos) << m;
  BlockHarness no_d(registry(), "PID", {{"N", 100}}, {{1, 1}}, {.period = 0.05});  // N unused without D
}
