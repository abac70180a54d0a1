#include "blocks/robotics/pose_from_vector.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace blockrun::blocks {

BlockInfo PoseFromVector::info() {
  return BlockInfo("PoseFromVector", "robotics",
                   "A pose vector to the 4x4 homogeneous matrix T = [R p; 0 0 0 1]: with orientation = "
                   "quaternion the input is 7x1 [x, y, z, qw, qx, qy, qz] (the quaternion normalised; a zero "
                   "one stops the run), with orientation = rpy it is 6x1 [x, y, z, roll, pitch, yaw], "
                   "R = Rz(yaw) Ry(pitch) Rx(roll) (the Z-Y-X Euler angles of DirectKinematics).")
      .param(ParamSpec::choice("orientation", {"quaternion", "rpy"}, "quaternion",
                               "quaternion: in is 7x1 [x y z qw qx qy qz]; rpy: in is 6x1 [x y z roll pitch yaw]"))
      .input("in", "the pose vector, 7x1 (quaternion) or 6x1 (rpy)")
      .output("T", "the 4x4 homogeneous matrix");
}

PoseFromVector::PoseFromVector(const Params& params)
    : Block(params), rpy_(params.string("orientation") == "rpy") {
  add_input("in", /*feedthrough=*/true);
  add_output("T");
}

void PoseFromVector::infer_sizes(SizeContext& sizes) {
  const Size s = sizes.input(0);
  const int want = rpy_ ? 6 : 7;
  if (s.rows != want || s.cols != 1)
    throw sizes.input_error(0, "is " + s.str() + " but orientation '" + (rpy_ ? "rpy" : "quaternion") + "' takes " +
                                   std::to_string(want) + "x1",
                            rpy_ ? "feed [x, y, z, roll, pitch, yaw], or set orientation to quaternion for 7x1"
                                 : "feed [x, y, z, qw, qx, qy, qz], or set orientation to rpy for 6x1");
  sizes.set_output(0, {4, 4});
}

void PoseFromVector::output(const Step& step) {
  const double* v = in(0).data();
  Eigen::Map<Eigen::Matrix4d> T(out(0).data());
  Eigen::Matrix3d R;
  if (rpy_) {
    R = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  } else {
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!(norm > 0) || !std::isfinite(norm)) [[unlikely]]
      throw run_failure(step, "the quaternion [qw, qx, qy, qz] is zero (or not finite): it is no rotation");
    q.coeffs() /= norm;
    R = q.toRotationMatrix();
  }
  T.setIdentity();
  T.topLeftCorner<3, 3>() = R;
  T.block<3, 1>(0, 3) = Eigen::Map<const Eigen::Vector3d>(v);
}

}  // namespace blockrun::blocks
