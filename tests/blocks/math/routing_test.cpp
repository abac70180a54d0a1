// Transpose, Mux, Demux, Selector: blocks that move elements without arithmetic.
#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "blocks/math/demux.hpp"
#include "blocks/math/mux.hpp"
#include "blocks/math/selector.hpp"
#include "blocks/math/transpose.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::registry;
using blockrun::test::col;
Error routing_refusal(const std::string& type, const Json& params, std::vector<Size> sizes) {
  try {
    BlockHarness h(registry(), type, params, std::move(sizes));
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << type << " " << params.dump() << ": not refused";
  return Error("(not refused)");
}
bool says(const Error& e, const std::string& text) { return std::string(e.what()).find(text) != std::string::npos; }
}  // namespace

TEST(Transpose, SwapsRowsAndColumns) {
  BlockHarness h(registry(), "Transpose", Json::object(), {{2, 3}});
  EXPECT_EQ(h.output_size(), (Size{3, 2}));
  Eigen::MatrixXd u(2, 3);
  u << 1, 2, 3, 4, 5, 6;
  h.set_input(0, u);
  Eigen::MatrixXd expected(3, 2);
  expected << 1, 4, 2, 5, 3, 6;
  EXPECT_EQ(h.output(), expected);
}

TEST(Mux, StacksVectorsInOrder) {
  BlockHarness h(registry(), "Mux", {{"inputs", 3}}, {{2, 1}, {1, 1}, {3, 1}});
  ASSERT_EQ(h.block().input_count(), 3);
  EXPECT_EQ(h.block().input_port(2).name, "in3");
  EXPECT_EQ(h.output_size(), (Size{6, 1}));
  h.set_input(0, col({1, 2}));
  h.set_input(1, col({3}));
  h.set_input(2, col({4, 5, 6}));
  EXPECT_EQ(h.output(), col({1, 2, 3, 4, 5, 6}));
}

TEST(Mux, DefaultsToTwoInputs) {
  BlockHarness h(registry(), "Mux", Json::object(), {{1, 1}, {1, 1}});
  h.set_input(0, col({7}));
  h.set_input(1, col({-8}));
  EXPECT_EQ(h.output(), col({7, -8}));
}

TEST(Mux, RefusesMatricesAndNoInputs) {
  const Error m = routing_refusal("Mux", {{"inputs", 2}}, {{2, 1}, {2, 2}});
  EXPECT_EQ(m.where().port, "in2");
  EXPECT_TRUE(says(m, "2x2")) << m.what();
  const Error row = routing_refusal("Mux", {{"inputs", 2}}, {{1, 3}, {2, 1}});
  EXPECT_TRUE(says(row, "Transpose")) << row.what();
  const Error zero = routing_refusal("Mux", {{"inputs", 0}}, {});
  EXPECT_EQ(zero.where().parameter, "inputs") << zero.what();
}

TEST(Demux, CountSplitsEqually) {
  BlockHarness h(registry(), "Demux", {{"outputs", 2}}, {{4, 1}});
  ASSERT_EQ(h.block().output_count(), 2);
  EXPECT_EQ(h.block().output_port(1).name, "out2");
  EXPECT_EQ(h.output_size(1), (Size{2, 1}));
  h.set_input(0, col({1, 2, 3, 4}));
  h.output();
  EXPECT_EQ(h.out(0), col({1, 2}));
  EXPECT_EQ(h.out(1), col({3, 4}));
}

TEST(Demux, DefaultIsTwoOutputs) {
  BlockHarness h(registry(), "Demux", Json::object(), {{2, 1}});
  EXPECT_EQ(h.block().output_count(), 2);
  h.set_input(0, col({5, 6}));
  h.output();
  EXPECT_EQ(h.out(1), col({6}));
}

TEST(Demux, WidthsSplitInOrder) {
  BlockHarness h(registry(), "Demux", {{"outputs", {1, 3, 2}}}, {{6, 1}});
  ASSERT_EQ(h.block().output_count(), 3);
  EXPECT_EQ(h.output_size(1), (Size{3, 1}));
  h.set_input(0, col({1, 2, 3, 4, 5, 6}));
  h.output();
  EXPECT_EQ(h.out(0), col({1}));
  EXPECT_EQ(h.out(1), col({2, 3, 4}));
  EXPECT_EQ(h.out(2), col({5, 6}));
}

TEST(Demux, RefusesCountsThatDoNotDivideAndWidthsThatDoNotAddUp) {
  const Error count = routing_refusal("Demux", {{"outputs", 3}}, {{4, 1}});
  EXPECT_EQ(count.where().port, "in");
  EXPECT_TRUE(says(count, "4 elements")) << count.what();
  EXPECT_TRUE(says(count, "3 equal")) << count.what();
  const Error widths = routing_refusal("Demux", {{"outputs", {2, 3}}}, {{4, 1}});
  EXPECT_TRUE(says(widths, "add up to 5")) << widths.what();
  const Error zero = routing_refusal("Demux", {{"outputs", {2, 0}}}, {{2, 1}});
  EXPECT_EQ(zero.where().parameter, "outputs") << zero.what();
  const Error half = routing_refusal("Demux", {{"outputs", 1.5}}, {{3, 1}});
  EXPECT_EQ(half.where().parameter, "outputs") << half.what();
  const Error matrix = routing_refusal("Demux", {{"outputs", 2}}, {{2, 2}});
  EXPECT_TRUE(says(matrix, "2x2")) << matrix.what();
}

TEST(Selector, PicksOneBasedIndicesInOrderWithRepeats) {
  BlockHarness h(registry(), "Selector", {{"indices", {3, 1, 3}}}, {{3, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  h.set_input(0, col({10, 20, 30}));
  EXPECT_EQ(h.output(), col({30, 10, 30}));
}

TEST(Selector, ScalarIndexAndLinearIndexIntoAMatrix) {
  BlockHarness one(registry(), "Selector", {{"indices", 2}}, {{3, 1}});
  one.set_input(0, col({10, 20, 30}));
  EXPECT_EQ(one.output(), col({20}));

  BlockHarness pose(registry(), "Selector", {{"indices", {13, 14, 15}}}, {{4, 4}});
  Eigen::MatrixXd t = Eigen::MatrixXd::Identity(4, 4);
  t.col(3) << 0.5, -0.25, 1, 1;
  pose.set_input(0, t);
  EXPECT_EQ(pose.output(), col({0.5, -0.25, 1}));
}

TEST(Selector, RefusesOutOfRangeAndZeroIndices) {
  const Error range = routing_refusal("Selector", {{"indices", {1, 4}}}, {{3, 1}});
  EXPECT_EQ(range.where().port, "in");
  EXPECT_TRUE(says(range, "3x1")) << range.what();
  EXPECT_TRUE(says(range, "element 4")) << range.what();
  const Error zero = routing_refusal("Selector", {{"indices", {0, 1}}}, {{3, 1}});
  EXPECT_EQ(zero.where().parameter, "indices");
  EXPECT_TRUE(says(zero, "1-based")) << zero.what();
  const Error missing = routing_refusal("Selector", Json::object(), {{3, 1}});
  EXPECT_TRUE(says(missing, "indices")) << missing.what();
}
