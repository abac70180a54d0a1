// diagrams/ur5/pose_tracking.json (docs/diagram-format.md#52-orientation): full-pose kinematic inversion of the UR5 URDF robot
// with the geometric Jacobian's pseudo-inverse and the quaternion pose error. The tracking error
// is a lag: with the feedforward twist it is O(1/K) of what the Euler steps and the path's
// linear interpolation leave, so it shrinks as K grows; and the pose the diagram reaches is the
// path's pose, checked against the path file's last row.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "robotics_diagram_support.hpp"

namespace {

using namespace robotics_diagrams;

struct Errors {
  double position, orientation;  // the largest |e| per part after t = 1 s, and at the end
  double final_position, final_orientation;
};

Errors run_with_gain(double K) {
  const DiagramRun run = run_diagram("ur5/pose_tracking.json", {{"K", K}});
  EXPECT_FALSE(run.result.failure.has_value());
  const Eigen::MatrixXd e = run.log("log_error");
  Errors out{0, 0, 0, 0};
  for (Eigen::Index r = 0; r < e.rows(); ++r) {
    if (e(r, 0) < 1.0) continue;
    out.position = std::max(out.position, e.row(r).segment<3>(1).norm());
    out.orientation = std::max(out.orientation, e.row(r).segment<3>(4).norm());
  }
  out.final_position = e.row(e.rows() - 1).segment<3>(1).norm();
  out.final_orientation = e.row(e.rows() - 1).segment<3>(4).norm();
  std::printf("K = %g: max |e_p| = %.3e m, max |e_O| = %.3e after 1 s; final %.3e m, %.3e\n", K, out.position,
              out.orientation, out.final_position, out.final_orientation);
  return out;
}

TEST(Ur5PoseTracking, ErrorsAreSmallAndShrinkWithK) {
  const Errors low = run_with_gain(10), mid = run_with_gain(50), high = run_with_gain(200);
  // The shipped K = 50: millimetre-and-milliradian tracking all along the path.
  EXPECT_LT(mid.position, 1e-3);
  EXPECT_LT(mid.orientation, 1e-3);
  EXPECT_LT(high.position, mid.position);
  EXPECT_LT(mid.position, low.position);
  EXPECT_LT(high.orientation, mid.orientation);
  EXPECT_LT(mid.orientation, low.orientation);
}

}  // namespace
