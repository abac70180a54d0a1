// DiscreteStateSpace and the shared state-space checks (blocks/common/linear_system.hpp, shared with StateSpace):
// hand-worked steps, the feedthrough rule, D's default, and every size refusal.
#include "blocks/discrete/discrete_state_space.hpp"

#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/compile/resolve.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::col;
void expect_ss_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual(i), expected(i), 1e-14) << what << " element " << i;
}
// The refusal of constructing a DiscreteStateSpace with `params`: "parameter: message (hint)".
std::string dss_refusal(const Json& params, std::vector<Size> inputs = {{1, 1}}) {
  try {
    BlockHarness h(standard_registry(), "DiscreteStateSpace", params, std::move(inputs));
  } catch (const Error& e) {
    return (e.where().parameter.empty() ? "port " + e.where().port : e.where().parameter) + ": " + e.message() +
           " (" + e.hint() + ")";
  }
  return "accepted";
}
using blockrun::test::InputNotReady;
}  // namespace

TEST(DiscreteStateSpace, StepsByHand) {
  // x_{k+1} = [[1, 0.1], [0, 1]] x_k + [0; 0.1] u_k, y_k = [1 0] x_k, x_0 = [1; 2], u = 1:
  // x_1 = [1.2; 2.1], x_2 = [1.41; 2.2], x_3 = [1.63; 2.3].
  BlockHarness h(standard_registry(), "DiscreteStateSpace",
                 {{"A", {{1, 0.1}, {0, 1}}}, {"B", {0, 0.1}}, {"C", {{1, 0}}}, {"initial", {1, 2}}}, {{1, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);  // D = 0 (left out)
  EXPECT_TRUE(h.block().has_state());
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  expect_ss_near(h.out(), col({1}), "before the first hit: C x_0");
  h.set_input(0, col({1}));
  const double expected[] = {1, 1.2, 1.41, 1.63};
  for (double y : expected) expect_ss_near(h.step(), col({y}), "y");
}

TEST(DiscreteStateSpace, ANonZeroDMakesItDirectFeedthrough) {
  // a = 0.5, b = 1, c = 2, d = 3, u = 1, 2, -1: y_0 = 3, x_1 = 1, y_1 = 2 + 6 = 8, x_2 = 0.5 + 2 = 2.5,
  // y_2 = 5 - 3 = 2.
  BlockHarness h(standard_registry(), "DiscreteStateSpace", {{"A", 0.5}, {"B", 1}, {"C", 2}, {"D", 3}}, {{1, 1}});
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  const double u[] = {1, 2, -1}, y[] = {3, 8, 2};
  for (int k = 0; k < 3; ++k) {
    h.set_input(0, col({u[k]}));
    expect_ss_near(h.step(), col({y[k]}), "y_" + std::to_string(k));
  }
}

TEST(DiscreteStateSpace, MimoWithTwoStates) {
  // A = [[0, 1], [-0.5, 1]], B = [[1, 0], [0, 2]], C = [[1, 1], [0, 1], [2, 0]], D = 0 (3x2).
  // x_0 = [1; -1], u_0 = [1; 1]: y_0 = [0; -1; 2]; x_1 = [-1 + 1; -0.5 - 1 + 2] = [0; 0.5];
  // u_1 = [2; 0]: y_1 = [0.5; 0.5; 0]; x_2 = [0.5 + 2; 0.5] = [2.5; 0.5]; y_2 = [3; 0.5; 5].
  BlockHarness h(standard_registry(), "DiscreteStateSpace",
                 {{"A", {{0, 1}, {-0.5, 1}}}, {"B", {{1, 0}, {0, 2}}}, {"C", {{1, 1}, {0, 1}, {2, 0}}},
                  {"initial", {1, -1}}},
                 {{2, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  h.set_input(0, col({1, 1}));
  expect_ss_near(h.step(), col({0, -1, 2}), "y_0");
  h.set_input(0, col({2, 0}));
  expect_ss_near(h.step(), col({0.5, 0.5, 0}), "y_1");
  expect_ss_near(h.step(), col({3, 0.5, 5}), "y_2");
}

TEST(DiscreteStateSpace, ABAndCAreRequired) {
  for (const char* left_out : {"A", "B", "C"}) {
    Json params = {{"A", 0.5}, {"B", 1}, {"C", 2}};
    params.erase(left_out);
    const std::string m = dss_refusal(params);
    EXPECT_NE(m.find(std::string("missing parameter '") + left_out + "'"), std::string::npos) << m;
  }
}

TEST(DiscreteStateSpace, AScalarInitialFillsEveryState) {
  BlockHarness h(standard_registry(), "DiscreteStateSpace", {{"A", {{1, 0}, {0, 1}}}, {"B", {0, 0}}, {"C", {{1, 2}}}, {"initial", 3}},
                 {{1, 1}});
  expect_ss_near(h.out(), col({9}), "C x_0 with x_0 = [3; 3]");
}

TEST(DiscreteStateSpace, OutputSizeIsKnownBeforeTheInputs) {
  const Registry registry = standard_registry();
  const BlockInfo& info = registry.get("DiscreteStateSpace");
  auto block = info.make(
      resolve_params(info, {{"A", {{1, 0}, {0, 1}}}, {"B", {1, 1}}, {"C", {{1, 0}, {0, 1}}}}, "test", {}, ResolveContext{}));
  InputNotReady sizes;
  EXPECT_THROW(block->infer_sizes(sizes), SizeNotReady);
  ASSERT_EQ(sizes.set.count(0), 1u);
  EXPECT_EQ(sizes.set[0], (Size{2, 1}));
}

TEST(DiscreteStateSpace, InconsistentSizesAreRefusedNamingTheMatrixAndBothSizes) {
  const Json A = {{1, 0}, {0, 1}}, B = {0, 1}, C = {{1, 0}};
  std::string m = dss_refusal({{"A", A}, {"B", {1, 2, 3}}, {"C", C}});
  EXPECT_EQ(m.rfind("B: is 3x1 but must be n x m = 2x1: n = 2 from 'A' (which is 2x2)", 0), 0u) << m;
  m = dss_refusal({{"A", A}, {"B", B}, {"C", {1, 0}}});  // a column where a row was meant
  EXPECT_EQ(m.rfind("C: is 2x1 but must be p x n = 2x2: n = 2 from 'A' (which is 2x2)", 0), 0u) << m;
  m = dss_refusal({{"A", A}, {"B", B}, {"C", {1, 0, 0}}});
  EXPECT_NE(m.find("C: is 3x1"), std::string::npos) << m;
  m = dss_refusal({{"A", A}, {"B", {1, 1}}, {"C", {{1, 1}}}, {"D", {{1, 1}}}});
  EXPECT_EQ(m.rfind("D: is 1x2 but must be p x m = 1x1: m = 1 from 'B' (which is 2x1)", 0), 0u) << m;
  m = dss_refusal({{"A", A}, {"B", {1, 1}}, {"C", {{1, 1}}}, {"D", {1, 1}}});
  EXPECT_EQ(m.rfind("D: is 2x1 but must be p x m = 1x1: p = 1 from 'C' (which is 1x2)", 0), 0u) << m;
  m = dss_refusal({{"A", {{1, 2, 3}, {4, 5, 6}}}, {"B", B}, {"C", C}});
  EXPECT_EQ(m.rfind("A: is 2x3 but must be square", 0), 0u) << m;
  m = dss_refusal({{"A", A}, {"B", B}, {"C", C}, {"initial", {1, 2, 3}}});
  EXPECT_EQ(m.rfind("initial: is 3x1 but the system has n = 2 states", 0), 0u) << m;
  m = dss_refusal({{"A", 1}, {"B", {{1, 2}}}, {"C", 1}}, {{1, 1}});  // m = 2 from B, the input is 1x1
  EXPECT_EQ(m.rfind("port u: is 1x1, expected 2x1", 0), 0u) << m;
  // The transpose hint, where the transpose would fit.
  EXPECT_NE(dss_refusal({{"A", A}, {"B", B}, {"C", {1, 0}}}).find("A row is written [[a, b]]"), std::string::npos);
  EXPECT_EQ(dss_refusal({{"A", {{1}}}, {"B", 1}, {"C", {{1}, {2}}}, {"D", {{1, 2, 3}}}}).find("transpose"), std::string::npos);
  EXPECT_NE(dss_refusal({{"A", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {"B", {0, 0, 1}}, {"C", {1, 0, 0}}}).find("transpose"),
            std::string::npos);
}
