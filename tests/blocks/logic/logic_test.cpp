// Switch, RelationalOperator, LogicalOperator (docs/diagram-format.md#48-simulinks-common-blocks): hand-worked truth tables, the
// criteria at their threshold, scalar expansion and the refusals.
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

TEST(Switch, DefaultCriterionPassesAtTheThresholdItself) {
  BlockHarness h(registry(), "Switch", {{"threshold", 2}}, {{3, 1}, {3, 1}, {3, 1}});
  h.set_input(0, col({10, 20, 30}));
  h.set_input(1, col({1.999, 2, 2.001}));  // u2 >= 2: no, yes (on the threshold), yes
  h.set_input(2, col({-10, -20, -30}));
  EXPECT_EQ(h.output(), col({-10, 20, 30}));
}

TEST(Switch, StrictCriterionFailsAtTheThreshold) {
  BlockHarness h(registry(), "Switch", {{"criterion", "u2 > threshold"}, {"threshold", 2}}, {{3, 1}, {3, 1}, {3, 1}});
  h.set_input(0, col({10, 20, 30}));
  h.set_input(1, col({1.999, 2, 2.001}));
  h.set_input(2, col({-10, -20, -30}));
  EXPECT_EQ(h.output(), col({-10, -20, 30}));
}

TEST(Switch, NonZeroCriterionAndNaN) {
  BlockHarness h(registry(), "Switch", {{"criterion", "u2 ~= 0"}}, {{4, 1}, {4, 1}, {4, 1}});
  h.set_input(0, col({1, 2, 3, 4}));
  h.set_input(1, col({0, -0.0, 1e-300, kNaN}));  // NaN ~= 0 is true
  h.set_input(2, col({-1, -2, -3, -4}));
  EXPECT_EQ(h.output(), col({-1, -2, 3, 4}));
  BlockHarness at_least(registry(), "Switch", Json::object(), {{1, 1}, {1, 1}, {1, 1}});
  at_least.set_input(0, scalar(1));
  at_least.set_input(1, scalar(kNaN));  // NaN >= 0 is false
  at_least.set_input(2, scalar(-1));
  EXPECT_EQ(at_least.output(), scalar(-1));
}

TEST(Switch, ScalarControlAndScalarDataAreExpanded) {
  BlockHarness h(registry(), "Switch", Json::object(), {{2, 1}, {1, 1}, {1, 1}});
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  h.set_input(0, col({5, 6}));
  h.set_input(1, scalar(0));
  h.set_input(2, scalar(-7));
  EXPECT_EQ(h.output(), col({5, 6}));
  h.set_input(1, scalar(-1));
  EXPECT_EQ(h.output(), col({-7, -7}));
}

TEST(Switch, RefusesAnUnknownCriterionWithTheNearOne) {
  const std::string m = text(refusal("Switch", {{"criterion", "u2 >= treshold"}}, {{1, 1}, {1, 1}, {1, 1}}));
  EXPECT_NE(m.find("criterion"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'u2 >= threshold'"), std::string::npos) << m;
}

TEST(Switch, RefusesDataOfTwoSizesAndAThresholdItDoesNotUse) {
  const std::string m = text(refusal("Switch", Json::object(), {{2, 1}, {1, 1}, {3, 1}}));
  EXPECT_NE(m.find("3x1"), std::string::npos) << m;
  EXPECT_NE(m.find("2x1"), std::string::npos) << m;
  EXPECT_NE(text(refusal("Switch", {{"criterion", "u2 ~= 0"}, {"threshold", 1}}, {{1, 1}, {1, 1}, {1, 1}}))
                .find("not used"),
            std::string::npos);
}

TEST(RelationalOperator, EveryOperatorOnLessEqualGreater) {
  // u1 = (1, 2, 3) against u2 = 2: less, equal, greater.
  const std::vector<std::pair<std::string, Eigen::MatrixXd>> cases = {
      {"==", col({0, 1, 0})}, {"~=", col({1, 0, 1})}, {"<", col({1, 0, 0})},
      {"<=", col({1, 1, 0})}, {">", col({0, 0, 1})},  {">=", col({0, 1, 1})}};
  for (const auto& [op, expected] : cases) {
    BlockHarness h(registry(), "RelationalOperator", {{"operator", op}}, {{3, 1}, {1, 1}});
    h.set_input(0, col({1, 2, 3}));
    h.set_input(1, scalar(2));
    EXPECT_EQ(h.output(), expected) << op;
  }
}

TEST(RelationalOperator, DefaultIsLessEqualAndNaNComparesFalseButUnequal) {
  BlockHarness le(registry(), "RelationalOperator", Json::object(), {{1, 1}, {2, 1}});
  le.set_input(0, scalar(kNaN));
  le.set_input(1, col({0, kNaN}));
  EXPECT_EQ(le.output(), col({0, 0}));
  BlockHarness ne(registry(), "RelationalOperator", {{"operator", "~="}}, {{1, 1}, {1, 1}});
  ne.set_input(0, scalar(kNaN));
  ne.set_input(1, scalar(kNaN));
  EXPECT_EQ(ne.output(), scalar(1));
}

TEST(RelationalOperator, RefusesAnOperatorItDoesNotHave) {
  const std::string m = text(refusal("RelationalOperator", {{"operator", "!="}}, {{1, 1}, {1, 1}}));
  EXPECT_NE(m.find("'!=' is not a choice"), std::string::npos) << m;
}

TEST(LogicalOperator, TruthTablesOfTwoInputs) {
  // (a, b) = (0,0), (0,1), (1,0), (1,1), with -3 and 0.5 standing for true.
  const Eigen::MatrixXd a = col({0, 0, -3, 0.5}), b = col({0, 0.5, 0, -3});
  const std::vector<std::pair<std::string, Eigen::MatrixXd>> cases = {
      {"AND", col({0, 0, 0, 1})}, {"OR", col({0, 1, 1, 1})},  {"NAND", col({1, 1, 1, 0})},
      {"NOR", col({1, 0, 0, 0})}, {"XOR", col({0, 1, 1, 0})}};
  for (const auto& [op, expected] : cases) {
    BlockHarness h(registry(), "LogicalOperator", {{"operator", op}}, {{4, 1}, {4, 1}});
    h.set_input(0, a);
    h.set_input(1, b);
    EXPECT_EQ(h.output(), expected) << op;
  }
}

TEST(LogicalOperator, XorOfThreeIsOddParity) {
  BlockHarness h(registry(), "LogicalOperator", {{"operator", "XOR"}, {"inputs", 3}}, {{4, 1}, {4, 1}, {1, 1}});
  h.set_input(0, col({0, 1, 1, 0}));
  h.set_input(1, col({0, 1, 0, 0}));
  h.set_input(2, scalar(1));  // expanded: counts (1, 3, 2, 1)
  EXPECT_EQ(h.output(), col({1, 1, 0, 1}));
}

TEST(LogicalOperator, NotHasOneInputAndOneInputReducesTheOthers) {
  BlockHarness n(registry(), "LogicalOperator", {{"operator", "NOT"}}, {{3, 1}});
  EXPECT_EQ(n.block().input_count(), 1);
  n.set_input(0, col({0, 2, kNaN}));
  EXPECT_EQ(n.output(), col({1, 0, 0}));
  BlockHarness all(registry(), "LogicalOperator", {{"operator", "AND"}, {"inputs", 1}}, {{3, 1}});
  all.set_input(0, col({1, 2, 3}));
  EXPECT_EQ(all.output(), scalar(1));
  all.set_input(0, col({1, 0, 3}));
  EXPECT_EQ(all.output(), scalar(0));
}

TEST(LogicalOperator, RefusesNotWithTwoInputs) {
  const std::string m = text(refusal("LogicalOperator", {{"operator", "NOT"}, {"inputs", 2}}, {{1, 1}, {1, 1}}));
  EXPECT_NE(m.find("parameter 'inputs'"), std::string::npos) << m;
  EXPECT_NE(m.find("NOT takes exactly one input"), std::string::npos) << m;
  EXPECT_NE(text(refusal("LogicalOperator", {{"inputs", 0}}, {})).find("at least one"), std::string::npos);
}
