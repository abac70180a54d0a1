// Integrator, StateSpace and TransferFunction on their own (the harness), against hand-worked
// values: their outputs from the state, their derivatives, their sizes and refusals.
#include <gtest/gtest.h>

#include "blockrun.hpp"
#include "engine/testing/block_harness.hpp"

namespace blockrun {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

TEST(Integrator, OutputIsTheStateAndItsDerivativeTheInput) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", {1, 2}}}, {{2, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  EXPECT_TRUE(h.block().has_continuous_state());
  EXPECT_FALSE(h.block().has_state());  // no discrete state: continuous-rate under a solver
  EXPECT_EQ(h.state(), vec({1, 2}));
  h.set_input(0, vec({-3, 0.5}));
  EXPECT_EQ(h.derivatives(), vec({-3, 0.5}));
  h.set_state(vec({4, 5}));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(vec({4, 5})));
}

TEST(Integrator, ScalarInitialIsExpandedToTheInput) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", 7}}, {{3, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  EXPECT_EQ(h.state(), vec({7, 7, 7}));
}

TEST(Integrator, OnALimitItStopsOnlyWhenPushedOutwards) {
  BlockHarness h(standard_registry(), "Integrator", {{"initial", {0, 1, 0.5}}, {"lower", 0}, {"upper", 1}}, {{3, 1}});
  h.set_input(0, vec({-2, 2, 2}));
  EXPECT_EQ(h.derivatives(), vec({0, 0, 2}));  // at lower pushed down, at upper pushed up, inside free
  h.set_input(0, vec({2, -2, -2}));
  EXPECT_EQ(h.derivatives(), vec({2, -2, -2}));  // pushed back inwards: free
  h.set_state(vec({-0.25, 1.5, 0.5}));
  EXPECT_TRUE(h.block().project_state());
  EXPECT_EQ(h.output(), Eigen::MatrixXd(vec({0, 1, 0.5})));
  EXPECT_FALSE(h.block().project_state());
}

TEST(Integrator, StartingOutsideItsLimitsIsRefused) {
  try {
    BlockHarness h(standard_registry(), "Integrator", {{"initial", {0, 3}}, {"upper", 2}}, {{2, 1}});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "initial");
    EXPECT_NE(e.message().find("element 2 is 3, outside the limits [-inf, 2]"), std::string::npos) << e.what();
  }
}

TEST(StateSpace, OutputAndDerivativeAreTheMatrixEquations) {
  // x' = A x + B u, y = C x + D u with n = 2, m = 1, p = 2.
  const Json params = {{"A", {{0, 1}, {-2, -3}}}, {"B", {{0}, {1}}}, {"C", {{1, 0}, {0, 2}}},
                       {"D", {{0}, {0.5}}}, {"initial", {1, -1}}};
  BlockHarness h(standard_registry(), "StateSpace", params, {{1, 1}});
  EXPECT_TRUE(h.block().input_port(0).feedthrough);  // D != 0
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 4));
  EXPECT_EQ(h.derivatives(), vec({-1, -2 + 3 + 4}));  // (x2, -2 x1 - 3 x2 + u)
  EXPECT_EQ(h.output(), Eigen::MatrixXd(vec({1, -2 + 2})));  // (x1, 2 x2 + 0.5 u)
}

TEST(StateSpace, WithoutDItIsNotFeedthroughAndItsSizesAreChecked) {
  BlockHarness h(standard_registry(), "StateSpace", {{"A", -1}, {"B", 2}, {"C", 3}}, {{1, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  try {
    BlockHarness bad(standard_registry(), "StateSpace", {{"A", {{1, 0}, {0, 1}}}, {"B", {{1}, {1}}}, {"C", {{1, 0, 0}}}},
                     {{1, 1}});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "C");
    EXPECT_NE(e.message().find("is 1x3 but must be p x n = 1x2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BlockHarness(standard_registry(), "StateSpace", {{"A", -1}, {"B", 2}, {"C", 3}}, {{2, 1}}), Error);
}

TEST(TransferFunction, IsTheControllableCanonicalRealisation) {
  // (2 s + 3) / (2 s^2 + 4 s + 6) = (s + 1.5) / (s^2 + 2 s + 3): A = [-2 -3; 1 0], B = (1, 0),
  // C = (1, 1.5), D = 0.
  BlockHarness h(standard_registry(), "TransferFunction", {{"numerator", {2, 3}}, {"denominator", {2, 4, 6}}}, {{1, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);
  h.set_state(vec({1, 2}));
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 5));
  EXPECT_EQ(h.derivatives(), vec({-2 * 1 - 3 * 2 + 5, 1}));
  EXPECT_EQ(h.output()(0, 0), 1 + 1.5 * 2);
}

TEST(TransferFunction, EqualDegreesFeedThrough) {
  // (s + 4) / (s + 1) = 1 + 3 / (s + 1): A = -1, B = 1, C = 3, D = 1.
  BlockHarness h(standard_registry(), "TransferFunction", {{"numerator", {1, 4}}, {"denominator", {1, 1}}}, {{1, 1}});
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  h.set_state(vec({2}));
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 10));
  EXPECT_EQ(h.output()(0, 0), 3 * 2 + 10);
  EXPECT_EQ(h.derivatives(), vec({-2 + 10}));
}

TEST(TransferFunction, ImproperOrLeadingZeroIsRefused) {
  for (const auto& [params, parameter, text] :
       {std::tuple{Json{{"numerator", {1, 0, 0}}, {"denominator", {1, 1}}}, "numerator", "not proper"},
        std::tuple{Json{{"numerator", {1}}, {"denominator", {0, 1, 1}}}, "denominator", "starts with 0"}}) {
    try {
      BlockHarness h(standard_registry(), "TransferFunction", params, {{1, 1}});
      ADD_FAILURE() << "accepted " << params.dump();
    } catch (const Error& e) {
      EXPECT_EQ(e.where().parameter, parameter);
      EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace blockrun
