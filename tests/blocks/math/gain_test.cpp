#include "blocks/math/gain.hpp"

#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"

using namespace blockrun;

TEST(Gain, ScalarGainScalesEveryElement) {
  BlockHarness h(standard_registry(), "Gain", {{"gain", 2.5}}, {{3, 1}});
  h.set_input(0, Eigen::Vector3d(1, -2, 4));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector3d(2.5, -5, 10)));
}

TEST(Gain, MatrixGainMultipliesFromTheLeft) {
  BlockHarness h(standard_registry(), "Gain", {{"gain", {{1, 2}, {3, 4}, {5, 6}}}, {"multiplication", "matrix"}}, {{2, 1}});
  EXPECT_EQ(h.output_size(), (Size{3, 1}));
  h.set_input(0, Eigen::Vector2d(1, -1));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector3d(-1, -1, -1)));
}

TEST(Gain, ElementwiseSizeMismatchIsRefusedNamingThePort) {
  try {
    BlockHarness h(standard_registry(), "Gain", {{"gain", {1, 2}}}, {{3, 1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().port, "in");
    EXPECT_NE(std::string(e.what()).find("3x1"), std::string::npos) << e.what();
  }
}

TEST(Gain, ScalarGainScalesSignalsOfEveryCount) {
  // The loop is chosen with the sizes (written out for 1 and 4 elements, general
  // otherwise): every count gives K u element by element.
  for (int count = 1; count <= 8; ++count) {
    BlockHarness h(standard_registry(), "Gain", {{"gain", -0.75}}, {{count, 1}});
    Eigen::VectorXd u(count);
    for (int e = 0; e < count; ++e) u(e) = 1.0 / (e + 3) - 0.125 * e;
    h.set_input(0, u);
    const Eigen::MatrixXd y = h.output();
    ASSERT_EQ(y.size(), count);
    for (int e = 0; e < count; ++e) EXPECT_EQ(y(e), -0.75 * u(e)) << count << " elements, element " << e;
  }
}
