// Lecture 40's check of the forward kinematics: the shipped diagrams at regular joint values
// (0, 90, 180 degrees) against end-effector positions worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "robotics_diagram_support.hpp"
#include "tests/support/support.hpp"

using namespace robotics_diagrams;

namespace {

using blockrun::test::kPi;

// Each set is held for 1 s (zoh), dt = 0.25: the rows at t = s, s + 0.25, s + 0.5, s + 0.75 show set s.
void expect_sets(const Eigen::MatrixXd& log, const std::vector<std::vector<double>>& expected, const char* what) {
  ASSERT_EQ(log.rows(), 24) << what;
  for (Eigen::Index r = 0; r < log.rows(); ++r) {
    const auto s = static_cast<std::size_t>(std::floor(log(r, 0) + 1e-9));
    ASSERT_LT(s, expected.size());
    ASSERT_EQ(static_cast<std::size_t>(log.cols() - 1), expected[s].size());
    for (std::size_t c = 0; c < expected[s].size(); ++c)
      EXPECT_NEAR(log(r, 1 + static_cast<Eigen::Index>(c)), expected[s][c], 1e-12)
          << what << ": set " << s << " (t = " << log(r, 0) << "), coordinate " << c;
  }
}

}  // namespace

TEST(ForwardKinematicsDiagrams, ScaraAtRegularValues) {
  const DiagramRun run = run_diagram("lecture/forward_kinematics_scara.json");
  ASSERT_TRUE(run.result.completed);
  // x = 0.5 cos t1 + 0.5 cos(t1 + t2), y likewise with sin, z = 1 - d3, phi = t1 + t2 + t4.
  expect_sets(run.log("log_x"),
              {
                  {1.0, 0.0, 0.75, 0.0},           // (0, 0, 0.25, 0): stretched along x
                  {0.5, 0.5, 0.5, kPi / 2},        // (0, 90, 0.5, 0): elbow bent left
                  {0.5, -0.5, 0.5, 0.0},           // (0, -90, 0.5, 90): bent right, wrist back to 0
                  {0.0, 1.0, 0.0, kPi / 2},        // (90, 0, 1, 0): along y, on the floor
                  {0.0, 0.0, 0.5, 5 * kPi / 2},    // (90, 180, 0.5, 180): folded back onto the base axis
                  {0.5, -0.5, 0.75, -kPi},         // (-90, 90, 0.25, -180)
              },
              "scara");
}

TEST(ForwardKinematicsDiagrams, Planar3AtRegularValues) {
  const DiagramRun run = run_diagram("lecture/forward_kinematics_planar3.json");
  ASSERT_TRUE(run.result.completed);
  // Links 1.0, 0.8, 0.6: x = sum l_i cos(t1 + .. + ti), y with sin, z = 0, phi = t1 + t2 + t3.
  expect_sets(run.log("log_x"),
              {
                  {2.4, 0.0, 0.0, 0.0},            // (0, 0, 0): stretched along x
                  {1.0, 1.4, 0.0, kPi / 2},        // (0, 90, 0)
                  {0.0, 2.4, 0.0, kPi / 2},        // (90, 0, 0): stretched along y
                  {0.4, 0.8, 0.0, kPi},            // (0, 90, 90): link 3 back along -x
                  {0.0, -0.4, 0.0, 3 * kPi / 2},   // (90, 180, 0): links 2, 3 folded down past the base
                  {-1.6, -0.8, 0.0, kPi},          // (180, 90, -90)
              },
              "planar3");
}

TEST(ForwardKinematicsDiagrams, Arm4AtRegularValues) {
  const DiagramRun run = run_diagram("lecture/forward_kinematics_arm4.json");
  ASSERT_TRUE(run.result.completed);
  // The waist turns the vertical arm plane: with r = 0.5 c2 + 0.4 c23 + 0.15 c234 and
  // h = 0.5 s2 + 0.4 s23 + 0.15 s234, p = (r cos t1, r sin t1, 0.4 + h).
  expect_sets(run.log("log_x"),
              {
                  {1.05, 0.0, 0.4},    // 0: straight out along x
                  {0.0, 1.05, 0.4},    // waist 90: straight out along y
                  {0.0, 0.0, 1.45},    // shoulder 90: straight up
                  {0.5, 0.0, 0.95},    // elbow 90: forearm and hand up
                  {0.4, 0.0, 1.05},    // (0, 90, -90, 90): upper arm up, forearm out, hand up
                  {-0.65, 0.0, 0.8},   // (180, 0, 90, -90): behind, forearm up, hand out
              },
              "arm4");
  // The pose at q = 0: two alpha = pi/2 turns about x: R = Rotx(pi) = diag(1, -1, -1).
  const Eigen::MatrixXd T = run.log("log_T");
  const double expected[16] = {1, 0, 0, 1.05, 0, -1, 0, 0, 0, 0, -1, 0.4, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(T(0, 1 + i), expected[i], 1e-12) << "T row by row, element " << i;
}
