#include "blocks/discrete/discrete_derivative.hpp"

#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"

using namespace blockrun;

TEST(DiscreteDerivative, FirstHitIsZeroThenBackwardDifferencesOverT) {
  BlockHarness h(standard_registry(), "DiscreteDerivative", Json::object(), {{1, 1}}, 0.5);
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  EXPECT_TRUE(h.block().has_state());
  const double u[] = {3, 4, 2, 2};
  const double y[] = {0, 2, -4, 0};  // (4-3)/0.5, (2-4)/0.5, (2-2)/0.5
  for (int k = 0; k < 4; ++k) {
    h.set_input(0, Eigen::MatrixXd::Constant(1, 1, u[k]));
    EXPECT_DOUBLE_EQ(h.step()(0, 0), y[k]) << "at step " << k;
  }
}

TEST(DiscreteDerivative, VectorInputDifferencesElementByElement) {
  BlockHarness h(standard_registry(), "DiscreteDerivative", Json::object(), {{2, 1}}, 0.25, 0.05);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  h.set_input(0, Eigen::Vector2d(1, -1));
  const Eigen::MatrixXd y0 = h.step();
  EXPECT_DOUBLE_EQ(y0(0), 0);
  EXPECT_DOUBLE_EQ(y0(1), 0);
  h.set_input(0, Eigen::Vector2d(2, 1));
  const Eigen::MatrixXd y1 = h.step();  // T is the period 0.25, not the base step
  EXPECT_DOUBLE_EQ(y1(0), 4);
  EXPECT_DOUBLE_EQ(y1(1), 8);
}

TEST(DiscreteDerivative, InitialIsThePreviousInputAndGainScales) {
  // K = 2, T = 0.5, u_{-1} = 1: y = 2 (u_k - u_{k-1}) / 0.5 = 4 (u_k - u_{k-1}).
  BlockHarness h(standard_registry(), "DiscreteDerivative", {{"initial", 1}, {"gain", 2}}, {{1, 1}}, 0.5);
  const double u[] = {3, 4, 2};
  const double y[] = {8, 4, -8};  // 4 (3 - 1), 4 (4 - 3), 4 (2 - 4)
  for (int k = 0; k < 3; ++k) {
    h.set_input(0, Eigen::MatrixXd::Constant(1, 1, u[k]));
    EXPECT_DOUBLE_EQ(h.step()(0, 0), y[k]) << "at step " << k;
  }
}

TEST(DiscreteDerivative, SimulinksDefaultInitialZeroGivesUZeroOverT) {
  BlockHarness h(standard_registry(), "DiscreteDerivative", {{"initial", 0}}, {{1, 1}}, 0.5);
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 3));
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 6);  // 3 / 0.5
}

TEST(DiscreteDerivative, WithoutInitialTheFirstHitIsStillZeroWhateverTheGain) {
  BlockHarness h(standard_registry(), "DiscreteDerivative", {{"gain", 3}}, {{1, 1}}, 0.5);
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 3));
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 0);
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 4));
  EXPECT_DOUBLE_EQ(h.step()(0, 0), 6);  // 3 (4 - 3) / 0.5
}

TEST(DiscreteDerivative, AScalarInitialSetsEveryElementAndAVectorOneEach) {
  BlockHarness scalar(standard_registry(), "DiscreteDerivative", {{"initial", 0.5}}, {{2, 1}}, 0.25);
  scalar.set_input(0, Eigen::Vector2d(1, -1));
  const Eigen::MatrixXd y = scalar.step();
  EXPECT_DOUBLE_EQ(y(0), 2);   // (1 - 0.5) / 0.25
  EXPECT_DOUBLE_EQ(y(1), -6);  // (-1 - 0.5) / 0.25
  BlockHarness vector(standard_registry(), "DiscreteDerivative", {{"initial", {1, 2}}}, {{2, 1}}, 1.0);
  vector.set_input(0, Eigen::Vector2d(2, 2));
  const Eigen::MatrixXd v = vector.step();
  EXPECT_DOUBLE_EQ(v(0), 1);
  EXPECT_DOUBLE_EQ(v(1), 0);
}

TEST(DiscreteDerivative, AnInitialOfAnotherSizeThanTheInputIsRefused) {
  try {
    BlockHarness h(standard_registry(), "DiscreteDerivative", {{"initial", {1, 2, 3}}}, {{2, 1}}, 1.0);
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is 2x1 but 'initial' is 3x1"), std::string::npos) << e.what();
  }
}
