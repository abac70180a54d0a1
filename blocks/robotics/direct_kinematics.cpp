#include "blocks/robotics/direct_kinematics.hpp"

#include "blocks/robotics/robot_cache.hpp"

namespace blockrun::blocks {

BlockInfo DirectKinematics::info() {
  return BlockInfo("DirectKinematics", "robotics",
                   "Forward kinematics of a DH or URDF robot (docs/diagram-format.md#5-robots). T = base * A_1(q_1) * ... * A_n(q_n) * tool, "
                   "standard DH A_i = Rotz(theta_i) Transz(d_i) Transx(a_i) Rotx(alpha_i) (modified: "
                   "Rotx(alpha_{i-1}) Transx(a_{i-1}) Rotz(theta_i) Transz(d_i)), theta = scale*q + offset for a "
                   "revolute joint, d = scale*q + offset for a prismatic one. x lists the task coordinates in "
                   "`task` order: x, y, z = the end effector's position T(1:3, 4) in the base frame; phi = "
                   "sum over revolute joints of s_i * theta_i (s_i = +-1, the z component of joint i's axis), "
                   "the rotation about the base z axis, defined only for arms whose joint axes all stay "
                   "parallel to the base z axis (SCARA, planar arms) and refused on any other arm; roll, pitch, "
                   "yaw = the Z-Y-X Euler angles of T (R = Rz(yaw) Ry(pitch) Rx(roll), pitch in [-pi/2, pi/2], "
                   "roll and yaw in (-pi, pi]; the run stops at pitch = +-pi/2). A URDF robot's joints are each "
                   "its origin followed by a rotation about (or a translation along) its axis. An output "
                   "that nothing reads is not computed.")
      .param(robot_param("robot", "the robot (a name from the diagram's `robots`)"))
      .param(ParamSpec::strings("task", Json::array({"x", "y", "z"}),
                                "the task coordinates, from x, y, z, phi, roll, pitch, yaw, in order"))
      .input("q", "the joint values, n x 1")
      .output("x", "the task vector, m x 1 (m = the length of `task`)")
      .output("T", "the 4x4 homogeneous pose of the end effector in the base frame");
}

DirectKinematics::DirectKinematics(const Params& params)
    : ChainBlock(params, task_param(params)), m_(kin_.task_size()) {
  add_input("q", /*feedthrough=*/true);
  add_output("x");
  add_output("T");
}

void DirectKinematics::infer_sizes(SizeContext& sizes) {
  expect_joint_vector(sizes, 0, kin_.robot());
  sizes.set_output(0, {m_, 1});
  sizes.set_output(1, {4, 4});
}

void DirectKinematics::output(const Step& step) {
  const bool want_x = output_used(0), want_T = output_used(1);
  if (!want_x && !want_T) return;
  const robot::Kinematics& kin = chain_->at(in(0).data());
  if (want_x) {
    if (kin.task_has_euler() && kin.at_euler_singularity()) [[unlikely]]
      throw run_failure(step, euler_singularity_message());
    Eigen::Map<Eigen::VectorXd> x(out(0).data(), m_);
    kin.task(x);
  }
  if (want_T) Eigen::Map<Eigen::Matrix4d>(out(1).data()) = kin.pose().matrix();
}

}  // namespace blockrun::blocks
