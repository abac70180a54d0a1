#include "blocks/sources/cubic_trajectory.hpp"

#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"

using namespace blockrun;

namespace {
void expect_col(const Eigen::MatrixXd& actual, double a, double b, const std::string& what) {
  ASSERT_EQ(actual.rows(), 2) << what;
  ASSERT_EQ(actual.cols(), 1) << what;
  EXPECT_DOUBLE_EQ(actual(0), a) << what;
  EXPECT_DOUBLE_EQ(actual(1), b) << what;
}
}  // namespace

// initial [0, 1], final [2, -1] (d = [2, -2]), t0 = 1, t1 = 3 (D = 2); steps of 0.5.
TEST(CubicTrajectory, BeforeAtStartMidEndAndAfter) {
  BlockHarness h(standard_registry(), "CubicTrajectory",
                 {{"initial", {0, 1}}, {"final", {2, -1}}, {"t0", 1}, {"t1", 3}}, {}, 0.5);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(h.output_size(i), (Size{2, 1}));
  struct Row {
    double t, p0, p1, v0, v1, a0, a1;
  };
  const Row rows[] = {
      {0.0, 0, 1, 0, 0, 0, 0},                            // before t0: initial, at rest
      {0.5, 0, 1, 0, 0, 0, 0},
      {1.0, 0, 1, 0, 0, 3, -3},                           // at t0: acc = 6d/D^2
      {1.5, 0.3125, 0.6875, 1.125, -1.125, 1.5, -1.5},    // s = 1/4: 3s^2-2s^3 = 5/32; (6s-6s^2)/D = 9/16; (6-12s)/D^2 = 3/4
      {2.0, 1, 0, 1.5, -1.5, 0, 0},                       // s = 1/2: half way, top speed 1.5d/D, no acceleration
      {2.5, 1.6875, -0.6875, 1.125, -1.125, -1.5, 1.5},
      {3.0, 2, -1, 0, 0, -3, 3},                          // at t1: acc = -6d/D^2
      {3.5, 2, -1, 0, 0, 0, 0},                           // after t1: final, at rest
  };
  for (const Row& r : rows) {
    h.step();
    const std::string at = "t=" + std::to_string(r.t);
    expect_col(h.out(0), r.p0, r.p1, "pos " + at);
    expect_col(h.out(1), r.v0, r.v1, "vel " + at);
    expect_col(h.out(2), r.a0, r.a1, "acc " + at);
  }
}

TEST(CubicTrajectory, InitialAndFinalOfDifferentSizesAreRefused) {
  try {
    BlockHarness h(standard_registry(), "CubicTrajectory", {{"initial", {0, 1}}, {"final", {2, -1, 3}}, {"t0", 0}, {"t1", 1}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "final");
  }
}

TEST(CubicTrajectory, EndNotAfterStartIsRefused) {
  try {
    BlockHarness h(standard_registry(), "CubicTrajectory", {{"initial", 0}, {"final", 1}, {"t0", 2}, {"t1", 2}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "t1");
  }
}
