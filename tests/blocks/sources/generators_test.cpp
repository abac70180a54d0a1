// Ground, PulseGenerator, SignalGenerator (docs/diagram-format.md#48-simulinks-common-blocks), and Terminator: values at hand-picked
// times, the pulse's and the square wave's edges on the step grid, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using namespace blockrun::test;

TEST(Ground, ZerosOfItsSize) {
  BlockHarness h(registry(), "Ground", {{"size", {2, 3}}}, {});
  EXPECT_EQ(h.output_size(), (Size{2, 3}));
  EXPECT_EQ(h.step(), Eigen::MatrixXd::Zero(2, 3));
  BlockHarness one(registry(), "Ground", Json::object(), {});
  EXPECT_EQ(one.output_size(), (Size{1, 1}));
  EXPECT_NE(text(refusal("Ground", {{"size", {0, 1}}}, {})).find("whole number >= 1"), std::string::npos);
  EXPECT_NE(text(refusal("Ground", {{"size", {3}}}, {})).find("[rows, cols]"), std::string::npos);
}

TEST(Terminator, TakesAnySignalAndHasNoOutput) {
  BlockHarness h(registry(), "Terminator", Json::object(), {{4, 2}});
  EXPECT_EQ(h.block().output_count(), 0);
  EXPECT_FALSE(h.block().has_state());
  EXPECT_FALSE(h.block().is_sink());
}

TEST(PulseGenerator, EdgesOnTheGridWithPeriodsThatAreNotBinaryFractions) {
  // P = 0.3, width 40 % (0.12 s), phase_delay 0.1, amplitude 2, dt = 0.01: on for
  // t in [0.1 + 0.3 m, 0.22 + 0.3 m), i.e. steps 10..21, 40..51, 70..81, ...
  BlockHarness h(registry(), "PulseGenerator", {{"amplitude", 2}, {"period", 0.3}, {"pulse_width", 40}, {"phase_delay", 0.1}},
                 {}, 0.01);
  for (long k = 0; k <= 200; ++k) {
    const bool on = k >= 10 && (k - 10) % 30 < 12;
    EXPECT_EQ(h.step()(0), on ? 2 : 0) << "k = " << k;
  }
}

TEST(PulseGenerator, DefaultsAndExactEdges) {
  // P = 1, 50 %: on at t = 0 (rising edge), off at t = 0.5 (falling edge), on again at t = 1.
  BlockHarness h(registry(), "PulseGenerator", Json::object(), {}, 0.25);
  const double expected[] = {1, 1, 0, 0, 1, 1, 0, 0, 1};
  for (int k = 0; k < 9; ++k) EXPECT_EQ(h.step()(0), expected[k]) << "k = " << k;
}

TEST(PulseGenerator, RefusesAWidthOutsideZeroToHundred) {
  for (double w : {0.0, 100.0, -5.0, 150.0}) {
    const std::string m = text(refusal("PulseGenerator", {{"pulse_width", w}}, {}));
    EXPECT_NE(m.find("parameter 'pulse_width'"), std::string::npos) << m;
    EXPECT_NE(m.find("in (0, 100)"), std::string::npos) << m;
  }
  EXPECT_NE(text(refusal("PulseGenerator", {{"period", 0}}, {})).find("must be > 0"), std::string::npos);
}

TEST(SignalGenerator, SineSquareSawtooth) {
  // f = 2 Hz, A = 3, dt = 0.0625: 8 steps per period of 0.5 s.
  BlockHarness sine(registry(), "SignalGenerator", {{"amplitude", 3}, {"frequency", 2}}, {}, 0.0625);
  BlockHarness square(registry(), "SignalGenerator", {{"waveform", "square"}, {"amplitude", 3}, {"frequency", 2}}, {},
                      0.0625);
  BlockHarness saw(registry(), "SignalGenerator", {{"waveform", "sawtooth"}, {"amplitude", 3}, {"frequency", 2}}, {},
                   0.0625);
  for (int k = 0; k <= 24; ++k) {
    const double t = 0.0625 * k;
    const int phase = k % 8;  // in eighths of a period
    EXPECT_DOUBLE_EQ(sine.step()(0), 3 * std::sin(2 * std::numbers::pi * 2 * t)) << "k = " << k;
    // +A where sin(2 pi f t) >= 0, the zeros included (+A at 0 and at the half period).
    EXPECT_EQ(square.step()(0), phase <= 4 ? 3 : -3) << "k = " << k;
    EXPECT_DOUBLE_EQ(saw.step()(0), 3 * (2 * phase / 8.0 - 1)) << "k = " << k;
  }
}

TEST(SignalGenerator, EdgesLandOnTheGridWithADecimalStep) {
  // f = 1/0.3 Hz with dt = 0.01: t_k*f is 30 m only approximately; the edges are still at k = 30 m.
  BlockHarness saw(registry(), "SignalGenerator", {{"waveform", "sawtooth"}, {"frequency", 1 / 0.3}}, {}, 0.01);
  for (int k = 0; k <= 90; ++k) {
    const double y = saw.step()(0);
    if (k % 30 == 0) EXPECT_EQ(y, -1) << "k = " << k;
  }
  EXPECT_NE(text(refusal("SignalGenerator", {{"frequency", -1}}, {})).find(">= 0 Hz"), std::string::npos);
  EXPECT_NE(text(refusal("SignalGenerator", {{"waveform", "triangle"}}, {})).find("not a choice"), std::string::npos);
}
