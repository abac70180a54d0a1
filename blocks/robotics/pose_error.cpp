#include "blocks/robotics/pose_error.hpp"

#include <cmath>

namespace blockrun::blocks {

namespace {

// Reads a 4x4 homogeneous matrix or a 7x1 [x y z qw qx qy qz]; false if the quaternion is zero.
bool pose_of(const double* data, bool matrix, Eigen::Vector3d& p, Eigen::Quaterniond& q) {
  if (matrix) {
    const Eigen::Map<const Eigen::Matrix4d> T(data);
    p = T.block<3, 1>(0, 3);
    q = Eigen::Quaterniond(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
  } else {
    p = Eigen::Map<const Eigen::Vector3d>(data);
    q = Eigen::Quaterniond(data[3], data[4], data[5], data[6]);
  }
  const double norm = q.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  q.coeffs() /= norm;
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the same rotation, eta >= 0
  return true;
}

void expect_pose(SizeContext& sizes, int port, const char* name) {
  const Size s = sizes.input(port);
  if ((s.rows == 4 && s.cols == 4) || (s.rows == 7 && s.cols == 1)) return;
  throw sizes.input_error(port, std::string(name) + " is " + s.str() + ", not a pose",
                          "feed a 4x4 homogeneous matrix (DirectKinematics' T, PoseFromVector) or a 7x1 "
                          "[x, y, z, qw, qx, qy, qz]");
}

}  // namespace

BlockInfo PoseError::info() {
  return BlockInfo("PoseError", "robotics",
                   "The pose error of the end effector (Siciliano 3.7.3): e = [p_d - p; e_O], 6x1, with the "
                   "quaternion orientation error e_O = eta*eps_d - eta_d*eps - eps_d x eps, where (eta, eps) "
                   "and (eta_d, eps_d) are the scalar and vector parts of the unit quaternions of T (actual) "
                   "and Td (desired), each taken with eta >= 0. Td and T are each a 4x4 homogeneous matrix or "
                   "a 7x1 [x, y, z, qw, qx, qy, qz] (the quaternion is normalised; a zero one stops the run). "
                   "With the geometric Jacobian (rows v; omega), qdot = J^+ ([pdot_d; omega_d] + K e) makes "
                   "the pose error converge.")
      .input("Td", "the desired pose, 4x4 or 7x1")
      .input("T", "the actual pose, 4x4 or 7x1")
      .output("e", "[p_d - p; e_O], 6x1");
}

PoseError::PoseError(const Params& params) : Block(params) {
  add_input("Td", /*feedthrough=*/true);
  add_input("T", /*feedthrough=*/true);
  add_output("e");
}

void PoseError::infer_sizes(SizeContext& sizes) {
  expect_pose(sizes, 0, "Td");
  expect_pose(sizes, 1, "T");
  sizes.set_output(0, {6, 1});
}

void PoseError::initialize() {
  for (int i = 0; i < 2; ++i) matrix_[i] = input_size(i).rows == 4;
}

bool PoseError::read_pose(int i, Eigen::Vector3d& p, Eigen::Quaterniond& q) const {
  return pose_of(in(i).data(), matrix_[i], p, q);
}

void PoseError::output(const Step& step) {
  Eigen::Vector3d pd, p;
  Eigen::Quaterniond qd, q;
  if (!read_pose(0, pd, qd) || !read_pose(1, p, q)) [[unlikely]]
    throw run_failure(step, "a pose's quaternion [qw, qx, qy, qz] is zero (or not finite): it is no rotation");
  auto e = out(0);
  e.block<3, 1>(0, 0) = pd - p;
  e.block<3, 1>(3, 0) = q.w() * qd.vec() - qd.w() * q.vec() - qd.vec().cross(q.vec());
}

}  // namespace blockrun::blocks
