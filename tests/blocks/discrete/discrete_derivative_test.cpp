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
