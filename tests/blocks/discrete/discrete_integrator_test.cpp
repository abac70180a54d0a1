#include "blocks/discrete/discrete_integrator.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "blocks/library.hpp"
#include "engine/compile/resolve.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {

using blockrun::test::col;
using blockrun::test::scalar;
using blockrun::test::expect_equal;


// Feeds the inputs one step each and checks the outputs phase 1 gives.
void run(BlockHarness& h, const std::vector<double>& inputs, const std::vector<double>& outputs) {
  ASSERT_EQ(inputs.size(), outputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    h.set_input(0, scalar(inputs[k]));
    const Eigen::MatrixXd y = h.step();
    EXPECT_DOUBLE_EQ(y(0, 0), outputs[k]) << "at step " << k;
  }
}

using blockrun::test::InputNotReady;

std::unique_ptr<Block> make(const std::string& type, const Json& params) {
  const Registry registry = standard_registry();
  const BlockInfo& info = registry.get(type);
  return info.make(resolve_params(info, params, "test", {}, ResolveContext{}));
}

}  // namespace

// K = 2, T = 0.25: K*T = 0.5.
TEST(DiscreteIntegrator, ForwardEulerOutputsTheStateThenAddsKTu) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"initial", 1}, {"gain", 2}}, {{1, 1}}, 0.25);
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  EXPECT_TRUE(h.block().has_state());
  EXPECT_DOUBLE_EQ(h.out()(0, 0), 1);  // before the first hit: the initial state
  // y0 = 1, x1 = 1 + 0.5*2 = 2; y1 = 2, x2 = 2 + 0.5*4 = 4; y2 = 4, x3 = 4 - 3 = 1; y3 = 1
  run(h, {2, 4, -6, 0}, {1, 2, 4, 1});
}

TEST(DiscreteIntegrator, BackwardEulerOutputsTheNewSum) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", 1}, {"gain", 2}, {"method", "backward_euler"}}, {{1, 1}}, 0.25);
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  EXPECT_DOUBLE_EQ(h.out()(0, 0), 1);
  // y0 = 1 + 0.5*2 = 2 = x1; y1 = 2 + 2 = 4; y2 = 4 - 3 = 1; y3 = 1 + 0 = 1
  run(h, {2, 4, -6, 0}, {2, 4, 1, 1});
}

TEST(DiscreteIntegrator, TrapezoidalOutputsHalfASTepAhead) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", 1}, {"gain", 2}, {"method", "trapezoidal"}}, {{1, 1}}, 0.25);
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  // K*T/2 = 0.25. y0 = 1 + 0.5 = 1.5, x1 = 2; y1 = 2 + 1 = 3, x2 = 4; y2 = 4 - 1.5 = 2.5, x3 = 1; y3 = 1
  run(h, {2, 4, -6, 0}, {1.5, 3, 2.5, 1});
}

TEST(DiscreteIntegrator, PeriodIsTheBlocksSampleTimeNotTheBaseStep) {
  // T = 0.5 on a base step of 0.1: x1 = 0 + 1*0.5*3 = 1.5.
  BlockHarness h(standard_registry(), "DiscreteIntegrator", Json::object(), {{1, 1}}, 0.5, 0.1);
  run(h, {3, 3, 0}, {0, 1.5, 3});
}

TEST(DiscreteIntegrator, ForwardEulerLimitsClampTheInitialStateAndEveryUpdate) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", 5}, {"gain", 2}, {"lower", -1}, {"upper", 3}}, {{1, 1}}, 0.25);
  EXPECT_DOUBLE_EQ(h.out()(0, 0), 3);  // x0 = clamp(5) = 3, shown before the first hit
  // y0 = 3, x1 = clamp(3 + 1) = 3; y1 = 3, x2 = clamp(3 - 3) = 0; y2 = 0, x3 = clamp(-3) = -1; y3 = -1
  run(h, {2, -6, -6, 0}, {3, 3, 0, -1});
}

TEST(DiscreteIntegrator, BackwardEulerLimitsClampTheOutputAndTheStateFollowsIt) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", 0}, {"gain", 2}, {"method", "backward_euler"}, {"lower", -1}, {"upper", 1.5}},
                 {{1, 1}}, 0.25);
  // y0 = clamp(0 + 1) = 1; y1 = clamp(1 + 1) = 1.5; y2 = clamp(1.5 + 1) = 1.5;
  // y3 = clamp(1.5 - 10) = -1; y4 = clamp(-1 + 0.25) = -0.75
  run(h, {2, 2, 2, -20, 0.5}, {1, 1.5, 1.5, -1, -0.75});
}

TEST(DiscreteIntegrator, TrapezoidalLimitsClampBothHalves) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", 0}, {"gain", 2}, {"method", "trapezoidal"}, {"lower", "-inf"}, {"upper", 1}},
                 {{1, 1}}, 0.25);
  // K*T/2 = 0.25. y0 = clamp(0.75) = 0.75, x1 = clamp(1.5) = 1; y1 = clamp(1.75) = 1, x2 = clamp(1.75) = 1;
  // y2 = clamp(1 - 1) = 0, x3 = -1; y3 = -1 - 2.5 = -3.5 (no lower limit), x4 = -6
  run(h, {3, 3, -4, -10, 0}, {0.75, 1, 0, -3.5, -6});
}

TEST(DiscreteIntegrator, VectorLimitsApplyElementByElement) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator",
                 {{"initial", {2, -3}}, {"lower", {-1, 0}}, {"upper", {1, "inf"}}}, {{2, 1}}, 1.0);
  expect_equal(h.out(), col({1, 0}), "x0 clamped");
  h.set_input(0, col({-5, 100}));
  expect_equal(h.step(), col({1, 0}), "y0");
  expect_equal(h.step(), col({-1, 100}), "y1");  // x1 = clamp(1 - 5, 0 + 100)
}

TEST(DiscreteIntegrator, VectorGainScalesEachElement) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"gain", {1, -2}}}, {{2, 1}}, 0.5);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  h.set_input(0, col({2, 2}));
  h.step();
  expect_equal(h.step(), col({1, -2}), "y1 = K .* T * u");
}

TEST(DiscreteIntegrator, ScalarInitialIsExpandedToTheInputsSize) {
  BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"initial", 4}}, {{3, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  expect_equal(h.out(), col({4, 4, 4}), "x0");
}

TEST(DiscreteIntegrator, VectorInitialSetsTheOutputSizeBeforeTheInputIsKnown) {
  auto block = make("DiscreteIntegrator", {{"initial", {1, 2, 3}}});
  InputNotReady sizes;
  EXPECT_NO_THROW(block->infer_sizes(sizes));  // it does not ask for the unknown input
  ASSERT_EQ(sizes.set.count(0), 1u);
  EXPECT_EQ(sizes.set[0], (Size{3, 1}));
}

TEST(DiscreteIntegrator, InputOfAnotherSizeThanInitialIsRefused) {
  try {
    BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"initial", {1, 2, 3}}}, {{2, 1}});
    FAIL() << "a 2x1 input into a 3x1 state was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().port, "in");
    EXPECT_NE(std::string(e.what()).find("2x1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3x1"), std::string::npos) << e.what();
  }
}

TEST(DiscreteIntegrator, LowerAboveUpperIsRefused) {
  try {
    BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"lower", {0, 2}}, {"upper", 1}}, {{2, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "lower");
    EXPECT_NE(e.message().find("element 2"), std::string::npos) << e.what();
  }
}

TEST(DiscreteIntegrator, LimitOfAnotherSizeThanInitialIsRefused) {
  try {
    BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"initial", {0, 0}}, {"upper", {1, 2, 3}}}, {{2, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "upper");
  }
}

TEST(DiscreteIntegrator, UnknownMethodIsRefusedWithTheNearestName) {
  try {
    BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"method", "trapezoid"}}, {{1, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "method");
    EXPECT_NE(e.hint().find("trapezoidal"), std::string::npos) << e.what();
  }
}

TEST(DiscreteIntegrator, LowerLimitOfPlusInfinityIsRefused) {
  try {
    BlockHarness h(standard_registry(), "DiscreteIntegrator", {{"lower", "inf"}}, {{1, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "lower");
  }
}
