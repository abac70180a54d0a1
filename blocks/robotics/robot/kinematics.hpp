// Kinematics of a serial robot, DH or axis joints (docs/diagram-format.md#45-robotics and #5-robots, #51-urdf-robots): joint transforms, forward
// kinematics, task coordinates, analytic and geometric Jacobians, their (damped) pseudo-inverse,
// manipulability and the null-space term of redundancy resolution.
//
// Built for blocks that run every step: each object is set up once (sizes checked, refusals
// thrown there) and its per-step methods never allocate on the heap. Inputs are taken as
// Eigen::Ref (an engine Signal, a VectorXd or a block binds without a copy) and outputs are written
// into preallocated matrices of the right size.
//
// Frames, "base frame": the world frame in which the robot's `base` transform is given; every pose
// and Jacobian below is expressed in it, and the end effector includes the `tool` transform.
#pragma once

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <string>
#include <vector>

#include "blocks/robotics/robot/robot.hpp"

namespace blockrun::robot {

// Largest sizes the fixed-capacity workspaces hold: n joints, m task rows.
inline constexpr int kMaxJoints = 16;
inline constexpr int kMaxTaskRows = 6;
// |cos(pitch)| below which the Z-Y-X Euler angles are at their singularity (pitch = +-pi/2).
inline constexpr double kEulerSingularity = 1e-9;

// Matrices with a fixed capacity and a run-time size: they live on the stack or inside their owner.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskRows, 1>;
using JacobianMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxJoints>;
using InverseMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxTaskRows>;
using TaskSquareMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;
using Twist = Eigen::Matrix<double, 6, 1>;  // vx vy vz wx wy wz

// ---------------------------------------------------------------------------------------------
// Task coordinates

// x, y, z: the end effector's position in the base frame. phi: the end effector's rotation angle
// about the base z axis, see Kinematics::phi(). roll, pitch, yaw: the Z-Y-X Euler angles of the end
// effector in the base frame (docs/diagram-format.md#52-orientation), see Kinematics::euler_angles().
enum class TaskCoordinate { X, Y, Z, Phi, Roll, Pitch, Yaw };
using Task = std::vector<TaskCoordinate>;

Task default_task();                                 // {x, y, z}
std::string task_name(TaskCoordinate coordinate);    // "x", "y", "z", "phi", "roll", "pitch", "yaw"
// Reads a task list such as ["x", "y", "phi"]. Refuses (blockrun::Error) an empty list, an unknown
// name (with a did-you-mean) and a repeated one.
Task task_from_names(const std::vector<std::string>& names);

// ---------------------------------------------------------------------------------------------
// Joints

// The joint's DH variables: theta = scale*q + offset for a revolute joint (else its fixed theta),
// d = scale*q + offset for a prismatic joint (else its fixed d).
double joint_theta(const Joint& joint, double q);
double joint_d(const Joint& joint, double q);

// A_i(q), the transform from frame i-1 to frame i:
//   standard: A_i = Rotz(theta_i) Transz(d_i) Transx(a_i) Rotx(alpha_i)
//     = [ ct  -st*ca   st*sa  a*ct ]
//       [ st   ct*ca  -ct*sa  a*st ]
//       [ 0    sa      ca     d    ]
//   modified (Craig): A_i = Rotx(alpha_{i-1}) Transx(a_{i-1}) Rotz(theta_i) Transz(d_i)
//     = [ ct     -st     0    a     ]
//       [ st*ca   ct*ca -sa  -sa*d  ]
//       [ st*sa   ct*sa  ca   ca*d  ]
//   (joint i's `a` and `alpha` are Craig's a_{i-1}, alpha_{i-1} in the modified convention).
//   axis: A_i = origin_i * Rot(axis_i, theta_i) (revolute) or origin_i * Trans(d_i * axis_i)
//     (prismatic), Rot(a, v) = cos v I + sin v [a]x + (1 - cos v) a a^T (Rodrigues).
Eigen::Isometry3d joint_transform(const Joint& joint, Convention convention, double q);
// Rot(a, angle) for a unit axis a (Rodrigues' formula).
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double angle);

// T(q) = base * A_1(q_1) ... A_n(q_n) * tool. q has n elements.
Eigen::Isometry3d forward_kinematics(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q);

// Why phi is undefined on this robot, or "" where it is defined: every joint's alpha a multiple of
// pi (axis joints: every origin's rotation keeps z parallel to z and every revolute axis is +-z)
// and a base whose rotation keeps z parallel to the base z axis (R_base * z = +-z), so that
// every joint axis stays parallel to the base z axis whatever q is.
std::string why_phi_is_undefined(const Robot& robot);

// ---------------------------------------------------------------------------------------------
// Kinematics: frames, task vector and Jacobians of one robot for one task list.
//
//   Kinematics kin(robot, task);     // set-up: refuses phi where it is undefined
//   kin.update(q);                   // every step: all frames, once
//   kin.task(x); kin.jacobian(J);    // reuse those frames
class Kinematics {
 public:
  // Refuses (blockrun::Error naming the robot, the joint and the reason) a robot with more than
  // kMaxJoints joints, and `phi` in the task on a robot where phi is undefined.
  explicit Kinematics(Robot robot, Task task = default_task());

  const Robot& robot() const { return robot_; }
  const Task& task_coordinates() const { return task_; }
  int dof() const { return n_; }
  int task_size() const { return m_; }

  // Computes every frame at q (n elements): frame 0 = base, frame i = base A_1 ... A_i
  // (i = 1..n), frame n+1 = the end effector, base A_1 ... A_n tool. Call before the queries below.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q);
  // The same from q's dof() values, without the size check (the blocks' step: sizes were checked
  // when the program was compiled).
  void update(const double* q);

  // The frames of the last update, for drawing the arm: frame_count() = n + 2.
  int frame_count() const { return static_cast<int>(frames_.size()); }
  const Eigen::Isometry3d& frame(int i) const { return frames_[std::min(i, pose_frame_)]; }
  // T: the end effector's pose in the base frame (the last frame).
  const Eigen::Isometry3d& pose() const { return frames_[pose_frame_]; }

  // The task vector x (task_size() elements) of the task list: x, y, z = T's translation, phi below.
  void task(Eigen::Ref<Eigen::VectorXd> x) const;

  // phi = sum over revolute joints i of s_i * theta_i, theta_i = scale_i*q_i + offset_i, where
  // s_i = +1 or -1 is the z component (in the base frame) of joint i's axis. It is the angle by
  // which the joints turn the end-effector frame about the base z axis away from its orientation
  // at theta = 0: R_ee(q) = Rotz(phi) R_ee(theta = 0) (not wrapped to (-pi, pi]). For a SCARA with
  // a plain base, phi = theta_1 + theta_2 + theta_4. Its rate is the z component of the angular
  // velocity. Defined only where why_phi_is_undefined() is "" (throws blockrun::Error otherwise).
  double phi() const;

  // The Z-Y-X Euler angles (roll, pitch, yaw) of the end effector: R = Rz(yaw) Ry(pitch) Rx(roll),
  //   pitch = atan2(-r31, sqrt(r11^2 + r21^2)) in [-pi/2, pi/2], yaw = atan2(r21, r11),
  //   roll = atan2(r32, r33), yaw and roll in (-pi, pi] (at pitch = +-pi/2: yaw = 0, roll from
  //   r12, r22). Their rates follow from the angular velocity w = T(pitch, yaw) [roll' pitch' yaw']:
  //     T = [ cy cp  -sy  0 ]        T^-1 w = [ (cy wx + sy wy) / cp              ]
  //         [ sy cp   cy  0 ]                 [ -sy wx + cy wy                    ]
  //         [ -sp     0   1 ]                 [ wz + sp (cy wx + sy wy) / cp      ]
  //   (cp = cos(pitch), sy = sin(yaw), ...), singular at pitch = +-pi/2 (det T = cp).
  Eigen::Vector3d euler_angles() const;
  bool task_has_euler() const { return task_has_euler_; }
  // Where T is singular: |cos(pitch)| < 1e-9, pitch = +-pi/2 to rounding. The task's Jacobian rows
  // for roll and yaw are then infinite: the blocks stop the run (naming block and time) first.
  bool at_euler_singularity() const;

  // The m x n analytic Jacobian of the task list (m = task_size()): the rows of the geometric
  // Jacobian for x, y, z (linear velocity vx, vy, vz) and phi (angular velocity wz); for roll,
  // pitch and yaw the rows of T^-1 J_omega (Siciliano's (3.64), T as at euler_angles()).
  void jacobian(Eigen::Ref<Eigen::MatrixXd> J) const;

  // The 6 x n geometric Jacobian in the base frame at the end effector (tool included), rows
  // vx vy vz wx wy wz. Column i, with z_i the unit axis and p_i a point of joint i's axis (standard
  // DH: frame i-1's z and origin; modified DH: frame i's; axis joints: R_i axis_i and frame i's
  // origin), p_e the end effector's position and s_i the joint's scale:
  //   revolute:  [ s_i * z_i x (p_e - p_i) ; s_i * z_i ]
  //   prismatic: [ s_i * z_i ; 0 ]
  void geometric_jacobian(Eigen::Ref<Eigen::MatrixXd> J) const;

  // dJ/dq_k (k 0-based) at the last update, of the task Jacobian (m x n) and of the geometric one
  // (6 x n). With o_i a point of joint i's axis and v_k, z_k, s_k as above, joint k moves axis i
  // only if k < i:
  //   dz_i/dq_k = s_k z_k x z_i (k < i, revolute k; else 0)
  //   do_i/dq_k = s_k z_k x (o_i - o_k) (k < i, revolute k), s_k z_k (k < i, prismatic k), else 0
  //   dp_e/dq_k = v_k (the linear part of column k)
  //   revolute i:  dJ_i = s_i [ dz_i x (p_e - o_i) + z_i x (dp_e - do_i) ; dz_i ]
  //   prismatic i: dJ_i = s_i [ dz_i ; 0 ]
  void jacobian_derivative(int k, Eigen::Ref<Eigen::MatrixXd> dJ) const;
  void geometric_jacobian_derivative(int k, Eigen::Ref<Eigen::MatrixXd> dJ) const;

  // w = sqrt(det(J J^T)) of the task Jacobian at the last update.
  double manipulability() const;

 private:
  const Eigen::Isometry3d& axis_frame(int i) const;  // DH: the frame whose z is joint i's axis (0-based i)
  Eigen::Vector3d axis_direction(int i) const;       // z_i, joint i's unit axis in the base frame
  Eigen::Vector3d axis_point(int i) const;           // o_i, a point of joint i's axis
  void update_axis_joints(const double* q);  // update() of Convention::Axis
  Twist joint_column(int i) const;                    // column i (0-based) of the geometric Jacobian
  Twist joint_column_derivative(int i, int k) const;  // d(column i)/dq_k
  void put_task_rows(const Twist& source, double* out) const;  // the task's rows of a column, out[0..m)
  // jacobian() of a DH robot whose task has no Euler angles: J's columns straight from the frames.
  void dh_jacobian(double* J, Eigen::Index column_stride) const;
  // The task's rows of a column (linear; angular) where the task holds Euler angles: the Euler
  // angles' rows are Tinv applied to the angular part.
  void put_euler_rows(const Twist& column, const Eigen::Matrix3d& Tinv, double* out) const;
  void euler_inverse(Eigen::Matrix3d& Tinv) const;  // T(pitch, yaw)^-1 at the last update

  Robot robot_;
  Task task_;
  int n_ = 0, m_ = 0;                      // robot_.dof() and task_.size(), read every step
  std::vector<Eigen::Isometry3d> frames_;  // n + 2
  int pose_frame_ = 0;  // n + 1, or n where the tool is the identity (frame n+1 is frame n, not copied)
  // What update() needs of each joint, read once from the robot: the variable is theta or d.
  struct JointStep {
    bool revolute;
    double scale, offset;      // variable = scale * q + offset
    double a, d;               // d: the fixed d of a revolute joint
    double cos_alpha, sin_alpha;
    double cos_theta, sin_theta;  // of the fixed theta of a prismatic joint
  };
  std::vector<JointStep> steps_;
  // Convention::Axis: each joint's fixed origin and unit axis, and the axes in the base frame of
  // the last update (the DH path reads its axes from the frames' z columns instead).
  struct AxisStep {
    Eigen::Matrix3d origin_R;
    Eigen::Vector3d origin_p, axis;
  };
  std::vector<AxisStep> axis_steps_;
  std::vector<Eigen::Vector3d> axes_;
  bool axis_model_ = false;
  bool tool_is_identity_ = false;
  std::vector<int> twist_rows_;            // the row of a Twist each task coordinate reads
  bool task_has_phi_ = false;
  bool xyz_phi_task_ = false;              // the task is x, y, z, phi in that order
  double phi_sum() const;                  // phi() where it is defined
  bool task_has_euler_ = false;
  std::vector<double> thetas_;             // theta_i of the last update
  std::vector<double> axis_signs_;         // s_i for phi (empty where phi is undefined)
  std::string phi_undefined_;              // why phi is undefined, "" if it is defined
  mutable JacobianMatrix jacobian_;        // workspace of manipulability()
};

// ---------------------------------------------------------------------------------------------
// Inverses

// w = sqrt(det(J J^T)) for an m x n J with m <= kMaxTaskRows (0 where J J^T is singular).
double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J);

// The inverse of an m x n Jacobian (m <= kMaxTaskRows, n <= kMaxJoints), n x m:
//   damping = 0: the Moore-Penrose pseudo-inverse J^+ = V S^+ U^T from the SVD J = U S V^T, the
//     singular values below max(m, n) * eps * sigma_max taken as zero (MATLAB's pinv); for a
//     square regular J it is J^-1;
//   damping = lambda > 0: the damped least-squares inverse J^T (J J^T + lambda^2 I)^-1, computed
//     from the same SVD as V diag(sigma_k / (sigma_k^2 + lambda^2)) U^T (the same matrix, without
//     forming the ill-conditioned J J^T + lambda^2 I when lambda is small and J near singular).
class JacobianInverse {
 public:
  JacobianInverse(int rows, int cols, double damping = 0);  // refuses damping < 0 or too big a J
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double damping() const { return damping_; }
  // Jinv (cols x rows) from J (rows x cols).
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& J, Eigen::Ref<Eigen::MatrixXd> Jinv);

 private:
  int rows_, cols_;
  double damping_;
  JacobianMatrix J_;
  Eigen::JacobiSVD<JacobianMatrix> svd_;
};

// ---------------------------------------------------------------------------------------------
// Null space: qdot0 = (I - Jpinv J) k0 grad w(q), joint motion that leaves the task alone and
// climbs the objective w.
//   joint_limits:   w(q) = -1/(2n) sum_i ((q_i - qbar_i)/(qmax_i - qmin_i))^2, qbar_i the middle of
//                   joint i's range; grad w_i = -(1/n) (q_i - qbar_i)/(qmax_i - qmin_i)^2.
//   manipulability: w(q) = sqrt(det(J(q) J(q)^T)) for the given task; grad w analytic,
//                   dw/dq_k = w tr(J^T (J J^T)^-1 dJ/dq_k) with Kinematics::jacobian_derivative
//                   (exact to rounding; 0 at a singularity, where w has a kink).

enum class Objective { JointLimits, Manipulability };
// "joint_limits" or "manipulability"; refuses anything else with a did-you-mean.
Objective objective_from_name(const std::string& name);

class NullSpace {
 public:
  // Refuses k0 < 0 and, for joint_limits, a joint without finite limits (naming robot and joint).
  NullSpace(const Robot& robot, Objective objective, double k0, Task task = default_task());

  Objective objective() const { return objective_; }
  double k0() const { return k0_; }

  // w(q); and its gradient (n elements), returning w(q) as well.
  double value(const Eigen::Ref<const Eigen::VectorXd>& q);
  double gradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> grad);

  // qdot0 = (I - Jpinv J) k0 grad w(q) for the given J (m x n) and Jpinv (n x m); returns w(q).
  double compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& J,
                 const Eigen::Ref<const Eigen::MatrixXd>& Jpinv, Eigen::Ref<Eigen::VectorXd> qdot0);

 private:
  double manipulability_at(const Eigen::Ref<const Eigen::VectorXd>& q);

  Objective objective_;
  double k0_;
  int n_;
  JointVector middle_, range_;  // joint_limits: qbar_i and qmax_i - qmin_i
  Kinematics kinematics_;       // manipulability: J(q) of the task
  JacobianMatrix J_, dJ_, weights_;
  TaskSquareMatrix JJt_;
  Eigen::LLT<TaskSquareMatrix> llt_;
  JointVector grad_;
  TaskVector Jgrad_;
};

}  // namespace blockrun::robot
