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
