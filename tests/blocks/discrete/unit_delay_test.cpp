#include "blocks/discrete/unit_delay.hpp"

#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/compile/resolve.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::col;
using blockrun::test::expect_equal;
using blockrun::test::InputNotReady;
}  // namespace

TEST(UnitDelay, OutputsTheInitialValueThenThePreviousInput) {
  BlockHarness h(standard_registry(), "UnitDelay", {{"initial", {1, 2}}}, {{2, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  EXPECT_TRUE(h.block().has_state());
  expect_equal(h.out(), col({1, 2}), "before the first hit");
  h.set_input(0, col({5, 6}));
  expect_equal(h.step(), col({1, 2}), "y0 = x0");
  h.set_input(0, col({-7, 8}));
  expect_equal(h.step(), col({5, 6}), "y1 = u0");
  h.set_input(0, col({0, 0}));
  expect_equal(h.step(), col({-7, 8}), "y2 = u1");
}

TEST(UnitDelay, OutputDoesNotReadTheInputOfTheSameStep) {
  BlockHarness h(standard_registry(), "UnitDelay", Json::object(), {{1, 1}});
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 9));
  EXPECT_DOUBLE_EQ(h.output()(0, 0), 0);  // default initial 0
  h.update();
  EXPECT_DOUBLE_EQ(h.output()(0, 0), 9);
}

TEST(UnitDelay, ScalarInitialIsExpandedToTheInputsSize) {
  BlockHarness h(standard_registry(), "UnitDelay", {{"initial", 7}}, {{2, 2}});
  EXPECT_EQ(h.output_size(), (Size{2, 2}));
  expect_equal(h.out(), Eigen::MatrixXd::Constant(2, 2, 7), "x0");
}

TEST(UnitDelay, VectorInitialSetsTheOutputSizeBeforeTheInputIsKnown) {
  const Registry registry = standard_registry();
  const BlockInfo& info = registry.get("UnitDelay");
  auto block = info.make(resolve_params(info, {{"initial", {0, 0, 0, 0}}}, "test", {}, ResolveContext{}));
  InputNotReady sizes;
  EXPECT_NO_THROW(block->infer_sizes(sizes));  // it does not ask for the unknown input
  ASSERT_EQ(sizes.set.count(0), 1u);
  EXPECT_EQ(sizes.set[0], (Size{4, 1}));
}

TEST(UnitDelay, InputOfAnotherSizeThanInitialIsRefused) {
  try {
    BlockHarness h(standard_registry(), "UnitDelay", {{"initial", {1, 2}}}, {{3, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().port, "in");
    EXPECT_NE(std::string(e.what()).find("3x1"), std::string::npos) << e.what();
  }
}

TEST(UnitDelay, DelaysSignalsOfEveryCount) {
  // The copies are chosen with the sizes (written out for 1 and 4 elements, general
  // otherwise): every count outputs x_0, then the previous input, element by element.
  for (int count = 1; count <= 8; ++count) {
    BlockHarness h(standard_registry(), "UnitDelay", {{"initial", 0.5}}, {{count, 1}});
    Eigen::VectorXd u0(count), u1(count);
    for (int e = 0; e < count; ++e) {
      u0(e) = 1.0 + e;
      u1(e) = -2.0 * e - 0.25;
    }
    h.set_input(0, u0);
    expect_equal(h.step(), Eigen::MatrixXd::Constant(count, 1, 0.5), std::to_string(count) + " elements, y0 = x0");
    h.set_input(0, u1);
    expect_equal(h.step(), Eigen::MatrixXd(u0), std::to_string(count) + " elements, y1 = u0");
    h.set_input(0, u0);
    expect_equal(h.step(), Eigen::MatrixXd(u1), std::to_string(count) + " elements, y2 = u1");
  }
}
