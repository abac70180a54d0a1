// Lookup1D and Lookup2D (docs/diagram-format.md#48-simulinks-common-blocks): hand-worked values on, between and beyond breakpoints, the
// tie of `nearest`, `flat`, both extrapolations, bilinear interpolation, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using namespace blockrun::test;

namespace {
// breakpoints 0, 1, 3; table 10, 20, 0
Json table_params(const char* interpolation, const char* extrapolation = "clip") {
  return {{"breakpoints", {0, 1, 3}}, {"table", {10, 20, 0}}, {"interpolation", interpolation},
          {"extrapolation", extrapolation}};
}
Eigen::MatrixXd look(const Json& params, std::initializer_list<double> u) {
  BlockHarness h(registry(), "Lookup1D", params, {{static_cast<int>(u.size()), 1}});
  h.set_input(0, col(u));
  return h.output();
}
}  // namespace

TEST(Lookup1D, LinearOnBetweenAndBeyondTheBreakpoints) {
  // On 0, 1, 3: the table exactly; 0.25: 10 + 0.25*10 = 12.5; 2: 20 + (1/2)*(0 - 20) = 10;
  // 2.5: 20 - 0.75*20 = 5; beyond: clipped to 10 and 0.
  EXPECT_EQ(look(table_params("linear"), {0, 1, 3, 0.25, 2, 2.5, -5, 7}), col({10, 20, 0, 12.5, 10, 5, 10, 0}));
}

TEST(Lookup1D, LinearExtrapolationExtendsTheEndSegments) {
  // Below: slope 10 from (0, 10): u = -1 gives 0. Above: slope -10 from (3, 0): u = 4 gives -10.
  EXPECT_EQ(look(table_params("linear", "linear"), {-1, 4, 3, 0}), col({0, -10, 0, 10}));
}

TEST(Lookup1D, NearestTakesTheHigherBreakpointOnATie) {
  // Midpoints 0.5 and 2 are ties: 20 and 0. Just below them: 10 and 20.
  EXPECT_EQ(look(table_params("nearest"), {0.5, 2, 0.4999, 1.9999, 1, -1, 9}), col({20, 0, 10, 20, 20, 10, 0}));
}

TEST(Lookup1D, FlatHoldsTheValueOfTheLastBreakpointAtOrBelow) {
  EXPECT_EQ(look(table_params("flat"), {0, 0.999, 1, 2.999, 3, 100, -1}), col({10, 10, 20, 20, 0, 0, 10}));
}

TEST(Lookup1D, ElementByElementOnAMatrixAndNaN) {
  BlockHarness h(registry(), "Lookup1D", table_params("linear"), {{2, 2}});
  EXPECT_EQ(h.output_size(), (Size{2, 2}));
  Eigen::MatrixXd u(2, 2);
  u << 0.5, 1, 2, 3;
  h.set_input(0, u);
  Eigen::MatrixXd expected(2, 2);
  expected << 15, 20, 10, 0;
  EXPECT_EQ(h.output(), expected);
  EXPECT_TRUE(std::isnan(look(table_params("linear"), {std::numeric_limits<double>::quiet_NaN()})(0)));
}

TEST(Lookup1D, Refusals) {
  std::string m = text(refusal("Lookup1D", {{"breakpoints", {0, 2, 1}}, {"table", {1, 2, 3}}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'breakpoints'"), std::string::npos) << m;
  EXPECT_NE(m.find("not strictly increasing: element 3 (1) is not greater than element 2 (2)"), std::string::npos) << m;
  m = text(refusal("Lookup1D", {{"breakpoints", {0, 1, 1}}, {"table", {1, 2, 3}}}, {{1, 1}}));
  EXPECT_NE(m.find("not strictly increasing"), std::string::npos) << m;
  m = text(refusal("Lookup1D", {{"breakpoints", {0, 1, 2}}, {"table", {1, 2}}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'table'"), std::string::npos) << m;
  EXPECT_NE(m.find("has 2 elements but 'breakpoints' has 3"), std::string::npos) << m;
  m = text(refusal("Lookup1D", {{"breakpoints", {0}}, {"table", {1}}}, {{1, 1}}));
  EXPECT_NE(m.find("at least 2 breakpoints"), std::string::npos) << m;
  m = text(refusal("Lookup1D", table_params("nearest", "linear"), {{1, 1}}));
  EXPECT_NE(m.find("parameter 'extrapolation'"), std::string::npos) << m;
  m = text(refusal("Lookup1D", {{"breakpoints", {0, 1}}, {"table", {1, 2}}, {"interpolation", "cubic"}}, {{1, 1}}));
  EXPECT_NE(m.find("'cubic' is not a choice"), std::string::npos) << m;
}

namespace {
// rows 0, 1, 2; cols 0, 10; table(i, j) = 100*i + j/10*... written out:
//   r\c   0    10
//   0     0    1
//   1     10   11
//   2     40   41
Json table2d() {
  return {{"row_breakpoints", {0, 1, 2}}, {"col_breakpoints", {0, 10}}, {"table", {{0, 1}, {10, 11}, {40, 41}}}};
}
}  // namespace

TEST(Lookup2D, BilinearOnCornersEdgesAndInside) {
  BlockHarness h(registry(), "Lookup2D", table2d(), {{6, 1}, {6, 1}});
  // corner (1, 10) = 11; edge (0.5, 0) = 5; inside (1.5, 5): rows 1..2 at a = 0.5, cols at b = 0.5:
  // 0.25*(10 + 11 + 40 + 41) = 25.5; (0.25, 2.5): 0.75*0.75*0 + 0.25*0.75*10 + 0.75*0.25*1 + 0.25*0.25*11
  // = 1.875 + 0.1875 + 0.6875 = 2.75; clipped (5, -3) -> (2, 0) = 40; (-1, 99) -> (0, 10) = 1.
  h.set_input(0, col({1, 0.5, 1.5, 0.25, 5, -1}));
  h.set_input(1, col({10, 0, 5, 2.5, -3, 99}));
  EXPECT_EQ(h.output(), col({11, 5, 25.5, 2.75, 40, 1}));
}

TEST(Lookup2D, AScalarInputIsExpanded) {
  BlockHarness h(registry(), "Lookup2D", table2d(), {{1, 1}, {3, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  h.set_input(0, scalar(2));
  h.set_input(1, col({0, 5, 10}));
  EXPECT_EQ(h.output(), col({40, 40.5, 41}));
}

TEST(Lookup2D, Refusals) {
  Json p = table2d();
  p["table"] = {{0, 1}, {10, 11}};
  std::string m = text(refusal("Lookup2D", p, {{1, 1}, {1, 1}}));
  EXPECT_NE(m.find("parameter 'table'"), std::string::npos) << m;
  EXPECT_NE(m.find("is 2x2 but the breakpoints make it 3x2"), std::string::npos) << m;
  p = table2d();
  p["col_breakpoints"] = {10, 0};
  m = text(refusal("Lookup2D", p, {{1, 1}, {1, 1}}));
  EXPECT_NE(m.find("parameter 'col_breakpoints'"), std::string::npos) << m;
  m = text(refusal("Lookup2D", table2d(), {{2, 1}, {3, 1}}));
  EXPECT_NE(m.find("3x1"), std::string::npos) << m;
}
