#include "blocks/robotics/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/error.hpp"

namespace blockrun::robot {

namespace {

const std::vector<std::string> kTaskNames = {"x", "y", "z", "phi", "roll", "pitch", "yaw"};
const std::vector<std::string> kObjectiveNames = {"joint_limits", "manipulability"};

// How far from exact a multiple of pi or a unit axis may be (rounding in "pi/2" and the like).
constexpr double kAxisTolerance = 1e-9;

std::string six_digits(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string robot_label(const Robot& robot) { return "robot '" + robot.name + "'"; }

// A programming error of the caller (a block handing matrices of the wrong size).
[[noreturn, gnu::noinline]] void size_error(const char* what, Eigen::Index rows, Eigen::Index cols,
                                            Eigen::Index want_rows, Eigen::Index want_cols) {
  throw std::invalid_argument(std::string(what) + " is " + std::to_string(rows) + "x" + std::to_string(cols) +
                              ", expected " + std::to_string(want_rows) + "x" + std::to_string(want_cols));
}
// Inline: the step loop's queries make this check every step.
inline void require_size(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                         Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols) [[unlikely]]
    size_error(what, rows, cols, want_rows, want_cols);
}

bool is_multiple_of_pi(double angle) { return std::abs(std::sin(angle)) < kAxisTolerance; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Task coordinates

Task default_task() { return {TaskCoordinate::X, TaskCoordinate::Y, TaskCoordinate::Z}; }

std::string task_name(TaskCoordinate coordinate) { return kTaskNames[static_cast<int>(coordinate)]; }

Task task_from_names(const std::vector<std::string>& names) {
  if (names.empty()) throw Error("the task list is empty", {}, "list task coordinates from: " + join(kTaskNames));
  Task task;
  for (const std::string& name : names) {
    const auto found = std::find(kTaskNames.begin(), kTaskNames.end(), name);
    if (found == kTaskNames.end())
      throw Error("unknown task coordinate '" + name + "'", {}, did_you_mean(name, kTaskNames));
    const auto coordinate = static_cast<TaskCoordinate>(found - kTaskNames.begin());
    if (std::find(task.begin(), task.end(), coordinate) != task.end())
      throw Error("task coordinate '" + name + "' is listed twice", {}, "list each coordinate once");
    task.push_back(coordinate);
  }
  return task;
}

// ---------------------------------------------------------------------------------------------
// Joints

double joint_theta(const Joint& joint, double q) {
  return joint.type == JointType::Revolute ? joint.scale * q + joint.offset : joint.theta;
}

double joint_d(const Joint& joint, double q) {
  return joint.type == JointType::Prismatic ? joint.scale * q + joint.offset : joint.d;
}

namespace {

// The DH transform of section 5 from theta, d, a and alpha's cosine and sine.
Eigen::Isometry3d dh_transform(Convention convention, double theta, double d, double a, double ca, double sa) {
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Isometry3d A;
  Eigen::Matrix4d& m = A.matrix();
  if (convention == Convention::Standard) {
    m << ct, -st * ca, st * sa, a * ct,
         st, ct * ca, -ct * sa, a * st,
         0, sa, ca, d,
         0, 0, 0, 1;
  } else {
    m << ct, -st, 0, a,
         st * ca, ct * ca, -sa, -sa * d,
         st * sa, ct * sa, ca, ca * d,
         0, 0, 0, 1;
  }
  return A;
}

}  // namespace

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  Eigen::Matrix3d R;
  R << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
       t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
       t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  return R;
}

Eigen::Isometry3d joint_transform(const Joint& joint, Convention convention, double q) {
  if (convention == Convention::Axis) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double v = joint.scale * q + joint.offset;
    if (joint.type == JointType::Revolute)
      motion.linear() = axis_rotation(joint.axis, v);
    else
      motion.translation() = v * joint.axis;
    return joint.origin * motion;
  }
  return dh_transform(convention, joint_theta(joint, q), joint_d(joint, q), joint.a, std::cos(joint.alpha),
                      std::sin(joint.alpha));
}

Eigen::Isometry3d forward_kinematics(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_size("q", q.rows(), q.cols(), robot.dof(), 1);
  Eigen::Isometry3d T = robot.base;
  for (int i = 0; i < robot.dof(); ++i) T = T * joint_transform(robot.joints[i], robot.convention, q(i));
  return T * robot.tool;
}

std::string why_phi_is_undefined(const Robot& robot) {
  const std::string reason =
      "phi (the rotation about the base z axis) is defined only for arms whose joint axes all stay "
      "parallel to the base z axis (every alpha a multiple of pi, a base that keeps z, as a SCARA or a "
      "planar arm): ";
  if (std::abs(std::abs(robot.base.linear()(2, 2)) - 1) > kAxisTolerance)
    return reason + robot_label(robot) + " has a base that tilts the z axis";
  if (robot.convention == Convention::Axis) {
    for (int i = 0; i < robot.dof(); ++i) {
      const Joint& joint = robot.joints[i];
      const std::string label = robot_label(robot) + ", joint " + std::to_string(i + 1) +
                                (joint.name.empty() ? "" : " ('" + joint.name + "')");
      if (std::abs(std::abs(joint.origin.linear()(2, 2)) - 1) > kAxisTolerance)
        return reason + label + " has an origin whose rotation tilts the z axis";
      if (joint.type == JointType::Revolute && std::abs(std::abs(joint.axis.z()) - 1) > kAxisTolerance)
        return reason + label + " turns about an axis that is not z";
    }
    return "";
  }
  for (int i = 0; i < robot.dof(); ++i)
    if (!is_multiple_of_pi(robot.joints[i].alpha))
      return reason + robot_label(robot) + ", joint " + std::to_string(i + 1) + " has alpha = " +
             six_digits(robot.joints[i].alpha);
  return "";
}

// ---------------------------------------------------------------------------------------------
// Kinematics

Kinematics::Kinematics(Robot robot, Task task)
    : robot_(std::move(robot)),
      task_(std::move(task)),
      n_(robot_.dof()),
      m_(static_cast<int>(task_.size())),
      frames_(robot_.dof() + 2, Eigen::Isometry3d::Identity()),  // frame 0, the base, set below once
      thetas_(robot_.dof(), 0.0),
      phi_undefined_(why_phi_is_undefined(robot_)) {
  const int n = robot_.dof();
  for (const Joint& joint : robot_.joints) {
    JointStep step;
    step.revolute = joint.type == JointType::Revolute;
    step.scale = joint.scale;
    step.offset = joint.offset;
    step.a = joint.a;
    step.d = joint.d;
    step.cos_alpha = std::cos(joint.alpha);
    step.sin_alpha = std::sin(joint.alpha);
    step.cos_theta = std::cos(joint.theta);
    step.sin_theta = std::sin(joint.theta);
    steps_.push_back(step);
    if (!step.revolute) thetas_[steps_.size() - 1] = joint.theta;
    axis_steps_.push_back({joint.origin.linear(), joint.origin.translation(), joint.axis});
  }
  axis_model_ = robot_.convention == Convention::Axis;
  axes_.assign(robot_.joints.size(), Eigen::Vector3d::UnitZ());
  if (n < 1 || n > kMaxJoints)
    throw Error(robot_label(robot_) + " has " + std::to_string(n) + " joints", {},
                "kinematics handles 1 to " + std::to_string(kMaxJoints) + " joints");
  if (task_.empty() || task_size() > kMaxTaskRows)
    throw Error("the task list has " + std::to_string(task_size()) + " coordinates", {},
                "list 1 to 6 of: " + join(kTaskNames));
  const bool wants_phi = std::find(task_.begin(), task_.end(), TaskCoordinate::Phi) != task_.end();
  if (wants_phi && !phi_undefined_.empty()) throw Error("task coordinate 'phi' is refused: " + phi_undefined_);
  tool_is_identity_ = robot_.tool.matrix() == Eigen::Matrix4d::Identity();
  frames_[0] = robot_.base;  // constant: update() starts from it
  pose_frame_ = tool_is_identity_ ? n : n + 1;
  // Rows of a Twist (x y z at 0..2, phi at 5); the Euler angles' rows 6..8 of an extended column.
  for (const TaskCoordinate c : task_)
    twist_rows_.push_back(c == TaskCoordinate::Phi ? 5 : c >= TaskCoordinate::Roll ? static_cast<int>(c) + 2 : static_cast<int>(c));
  task_has_phi_ = wants_phi;
  xyz_phi_task_ = twist_rows_ == std::vector<int>{0, 1, 2, 5};
  for (const TaskCoordinate c : task_) task_has_euler_ = task_has_euler_ || c >= TaskCoordinate::Roll;

  if (phi_undefined_.empty()) {
    // The joint axes do not move: read their z components at q = 0.
    update(Eigen::VectorXd::Zero(n));
    for (int i = 0; i < n; ++i) {
      axis_signs_.push_back(axis_direction(i).z() > 0 ? 1.0 : -1.0);
    }
  }
  jacobian_.resize(task_size(), n);
  update(Eigen::VectorXd::Zero(n));
}

namespace {

// out = T * A, A the joint's DH transform (see joint_transform), from T's columns: the rotation's
// columns x, y, z and the origin p move as each factor of A says, which costs a third of the 4x4
// product T * A.
//   standard, Rotz(theta) Transz(d) Transx(a) Rotx(alpha):
//     x' = ct x + st y,  y' = ct y - st x,  p' = p + d z + a x',
//     y'' = ca y' + sa z,  z'' = ca z - sa y'
//   modified, Rotx(alpha) Transx(a) Rotz(theta) Transz(d):
//     y' = ca y + sa z,  z' = ca z - sa y,  p' = p + a x,
//     x'' = ct x + st y',  y'' = ct y' - st x,  p'' = p' + d z'
// The columns are computed whole, as 4-vectors (two SIMD pairs each, where a 3-vector is a pair
// and a scalar), and only their top three rows are stored: the last row of every frame stays
// 0 0 0 1 as the constructor set it.
void apply_dh(Convention convention, const Eigen::Isometry3d& T, double ct, double st, double d, double a, double ca,
              double sa, Eigen::Isometry3d& out) {
  using Column = Eigen::Map<const Eigen::Vector4d, Eigen::Aligned16>;
  const double* m = T.matrix().data();
  const Eigen::Vector4d x = Column(m), y = Column(m + 4), z = Column(m + 8), p = Column(m + 12);
  Eigen::Vector4d x2, y2, z2, p2;
  if (convention == Convention::Standard) {
    const Eigen::Vector4d x1 = ct * x + st * y, y1 = ct * y - st * x;
    p2 = p + d * z + a * x1;
    x2 = x1;
    y2 = ca * y1 + sa * z;
    z2 = ca * z - sa * y1;
  } else {
    const Eigen::Vector4d y1 = ca * y + sa * z, z1 = ca * z - sa * y;
    p2 = p + a * x + d * z1;
    x2 = ct * x + st * y1;
    y2 = ct * y1 - st * x;
    z2 = z1;
  }
  auto R_out = out.linear();
  R_out.col(0) = x2.head<3>();
  R_out.col(1) = y2.head<3>();
  R_out.col(2) = z2.head<3>();
  out.translation() = p2.head<3>();
}

}  // namespace

// Every frame's last row stays 0 0 0 1 (set at construction): only the upper 3x4 is written.
void Kinematics::update(const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_size("q", q.rows(), q.cols(), dof(), 1);
  update(q.data());
}

void Kinematics::update(const double* q) {
  const int n = dof();
  if (axis_model_) [[unlikely]] {
    update_axis_joints(q);
    return;
  }
  for (int i = 0; i < n; ++i) {
    const JointStep& j = steps_[i];
    const double v = j.scale * q[i] + j.offset;  // the joint's variable: theta or d
    double ct = j.cos_theta, st = j.sin_theta, d = j.d;
    if (j.revolute) {
      ct = std::cos(v);
      st = std::sin(v);
      thetas_[i] = v;
    } else {
      d = v;
    }
    apply_dh(robot_.convention, frames_[i], ct, st, d, j.a, j.cos_alpha, j.sin_alpha, frames_[i + 1]);
  }
  if (!tool_is_identity_) frames_[n + 1] = frames_[n] * robot_.tool;
}

// Frame i+1 = frame i * origin * Motion: F = frame i * origin, then the rotation about (or the
// translation along) the axis a: R' = F_R Rot(a, v), p' = F_p (revolute); R' = F_R,
// p' = F_p + v F_R a (prismatic). The joint's axis in the base frame is F_R a either way.
void Kinematics::update_axis_joints(const double* q) {
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    const JointStep& j = steps_[i];
    const AxisStep& a = axis_steps_[i];
    const double v = j.scale * q[i] + j.offset;
    const Eigen::Isometry3d& T = frames_[i];
    const Eigen::Matrix3d FR = T.linear() * a.origin_R;
    const Eigen::Vector3d Fp = T.translation() + T.linear() * a.origin_p;
    axes_[i] = FR * a.axis;
    Eigen::Isometry3d& out = frames_[i + 1];
    if (j.revolute) {
      thetas_[i] = v;
      out.linear().noalias() = FR * axis_rotation(a.axis, v);
      out.translation() = Fp;
    } else {
      out.linear() = FR;
      out.translation() = Fp + v * axes_[i];
    }
  }
  if (!tool_is_identity_) frames_[n + 1] = frames_[n] * robot_.tool;
}

namespace {
[[noreturn, gnu::noinline]] void phi_refused(const std::string& why) { throw Error(why); }
}  // namespace

inline double Kinematics::phi_sum() const {
  const JointStep* const steps = steps_.data();
  const double* const signs = axis_signs_.data();
  const double* const thetas = thetas_.data();
  double sum = 0;
  for (int i = 0; i < n_; ++i)
    if (steps[i].revolute) sum += signs[i] * thetas[i];
  return sum;
}

double Kinematics::phi() const {
  if (!phi_undefined_.empty()) [[unlikely]]
    phi_refused(phi_undefined_);
  return phi_sum();
}

// For 3 or 4 task rows (x y z, x y z phi, ...) the rows are gathered in registers and stored
// whole: the block that reads them next (the LU of J, the Sum of e = xd - x) loads them in pairs
// straight from those stores, where element-by-element stores cannot be forwarded to a pair load
// and make it wait.
inline void Kinematics::put_task_rows(const Twist& source, double* out) const {
  const int* rows = twist_rows_.data();
  switch (task_size()) {
    case 4:
      Eigen::Map<Eigen::Vector4d>{out} = Eigen::Vector4d(source(rows[0]), source(rows[1]), source(rows[2]), source(rows[3]));
      return;
    case 3:
      Eigen::Map<Eigen::Vector3d>{out} = Eigen::Vector3d(source(rows[0]), source(rows[1]), source(rows[2]));
      return;
    default:
      for (int r = 0; r < task_size(); ++r) out[r] = source(rows[r]);
  }
}

Eigen::Vector3d Kinematics::euler_angles() const {
  const Eigen::Matrix3d& R = pose().linear();
  const double cp = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cp);
  double roll, yaw;
  if (cp < kEulerSingularity) {
    yaw = 0;
    roll = std::atan2(-R(1, 2), R(1, 1));
  } else {
    yaw = std::atan2(R(1, 0), R(0, 0));
    roll = std::atan2(R(2, 1), R(2, 2));
  }
  const double pi = 3.14159265358979323846;
  if (yaw <= -pi) yaw = pi;  // (-pi, pi]
  if (roll <= -pi) roll = pi;
  return {roll, pitch, yaw};
}

bool Kinematics::at_euler_singularity() const {
  const Eigen::Matrix3d& R = pose().linear();
  return std::hypot(R(0, 0), R(1, 0)) < kEulerSingularity;
}

void Kinematics::euler_inverse(Eigen::Matrix3d& Tinv) const {
  const Eigen::Vector3d e = euler_angles();
  const double cp = std::cos(e(1)), sp = std::sin(e(1)), cy = std::cos(e(2)), sy = std::sin(e(2));
  Tinv << cy / cp, sy / cp, 0,
          -sy, cy, 0,
          sp * cy / cp, sp * sy / cp, 1;
}

void Kinematics::put_euler_rows(const Twist& column, const Eigen::Matrix3d& Tinv, double* out) const {
  Eigen::Matrix<double, 9, 1> extended;
  extended << column, Tinv * column.tail<3>();
  for (int r = 0; r < task_size(); ++r) out[r] = extended(twist_rows_[r]);
}

void Kinematics::task(Eigen::Ref<Eigen::VectorXd> x) const {
  require_size("the task vector", x.rows(), x.cols(), task_size(), 1);
  if (task_has_euler_) [[unlikely]] {
    Eigen::Matrix<double, 9, 1> coordinates;
    coordinates << pose().translation(), 0, 0, task_has_phi_ ? phi() : 0, euler_angles();
    for (int r = 0; r < task_size(); ++r) x(r) = coordinates(twist_rows_[r]);
    return;
  }
  const Eigen::Vector3d p = pose().translation();
  if (xyz_phi_task_) {  // phi is defined: the constructor refused it otherwise
    Eigen::Map<Eigen::Vector4d>{x.data()} = Eigen::Vector4d(p.x(), p.y(), p.z(), phi_sum());
    return;
  }
  Twist coordinates;  // by the row of a twist each coordinate reads: x y z at 0..2, phi at 5
  coordinates << p, 0, 0, task_has_phi_ ? phi() : 0;
  put_task_rows(coordinates, x.data());
}

inline const Eigen::Isometry3d& Kinematics::axis_frame(int i) const {
  return frames_[robot_.convention == Convention::Standard ? i : i + 1];
}

inline Eigen::Vector3d Kinematics::axis_direction(int i) const {
  if (axis_model_) [[unlikely]]
    return axes_[i];
  return axis_frame(i).linear().col(2);
}

inline Eigen::Vector3d Kinematics::axis_point(int i) const {
  if (axis_model_) [[unlikely]]
    return frames_[i + 1].translation();
  return axis_frame(i).translation();
}

inline Twist Kinematics::joint_column(int i) const {
  const JointStep& joint = steps_[i];
  const Eigen::Vector3d z = axis_direction(i);
  Twist column;
  if (joint.revolute) {
    column.head<3>() = joint.scale * z.cross(pose().translation() - axis_point(i));
    column.tail<3>() = joint.scale * z;
  } else {
    column.head<3>() = joint.scale * z;
    column.tail<3>().setZero();
  }
  return column;
}

// Joint k moves joint i's axis only when k < i: dz_i = s_k z_k x z_i (revolute k), and a point of
// the axis with the velocity it gives that point: s_k z_k x (o_i - o_k) (revolute) or s_k z_k.
// The end effector moves with the linear part of column k.
Twist Kinematics::joint_column_derivative(int i, int k) const {
  const Joint& joint = robot_.joints[i];
  const Joint& mover = robot_.joints[k];
  const Eigen::Vector3d z = axis_direction(i), o = axis_point(i);
  Eigen::Vector3d dz = Eigen::Vector3d::Zero(), d_o = Eigen::Vector3d::Zero();
  if (k < i) {
    const Eigen::Vector3d zk = axis_direction(k);
    if (mover.type == JointType::Revolute) {
      dz = mover.scale * zk.cross(z);
      d_o = mover.scale * zk.cross(o - axis_point(k));
    } else {
      d_o = mover.scale * zk;
    }
  }
  Twist derivative;
  if (joint.type == JointType::Revolute) {
    const Eigen::Vector3d d_pe = joint_column(k).head<3>();
    derivative.head<3>() = joint.scale * (dz.cross(pose().translation() - o) + z.cross(d_pe - d_o));
    derivative.tail<3>() = joint.scale * dz;
  } else {
    derivative.head<3>() = joint.scale * dz;
    derivative.tail<3>().setZero();
  }
  return derivative;
}

void Kinematics::jacobian(Eigen::Ref<Eigen::MatrixXd> J) const {
  require_size("the Jacobian", J.rows(), J.cols(), task_size(), dof());
  if (task_has_euler_) [[unlikely]] {
    Eigen::Matrix3d Tinv;
    euler_inverse(Tinv);
    for (int i = 0; i < dof(); ++i) put_euler_rows(joint_column(i), Tinv, &J(0, i));
    return;
  }
  if (!axis_model_) return dh_jacobian(J.data(), J.outerStride());
  for (int i = 0; i < dof(); ++i) put_task_rows(joint_column(i), &J(0, i));
}

// joint_column(i) for each joint, with the same operations on the same values: z_i and o_i are
// frame i-1's (standard) or frame i's (modified) z column and origin, p_e the pose's origin;
// revolute [s z x (p_e - o); s z], prismatic [s z; 0], the cross product as Eigen forms it.
void Kinematics::dh_jacobian(double* J, Eigen::Index column_stride) const {
  const int n = n_;
  const double* const pe = pose().translation().data();
  const double px = pe[0], py = pe[1], pz = pe[2];
  const int first = robot_.convention == Convention::Standard ? 0 : 1;
  const Eigen::Isometry3d* const frames = frames_.data() + first;
  const JointStep* const steps = steps_.data();
  for (int i = 0; i < n; ++i) {
    const double* const f = frames[i].matrix().data();  // column-major 4x4: z at 8..10, o at 12..14
    const double zx = f[8], zy = f[9], zz = f[10];
    const double s = steps[i].scale;
    Twist column;
    if (steps[i].revolute) {
      const double rx = px - f[12], ry = py - f[13], rz = pz - f[14];
      column << s * (zy * rz - zz * ry), s * (zz * rx - zx * rz), s * (zx * ry - zy * rx), s * zx, s * zy, s * zz;
    } else {
      column << s * zx, s * zy, s * zz, 0, 0, 0;
    }
    double* const out = J + i * column_stride;
    if (xyz_phi_task_)
      Eigen::Map<Eigen::Vector4d>{out} = Eigen::Vector4d(column(0), column(1), column(2), column(5));
    else
      put_task_rows(column, out);
  }
}

void Kinematics::geometric_jacobian(Eigen::Ref<Eigen::MatrixXd> J) const {
  require_size("the geometric Jacobian", J.rows(), J.cols(), 6, dof());
  for (int i = 0; i < dof(); ++i) J.col(i) = joint_column(i);
}

void Kinematics::jacobian_derivative(int k, Eigen::Ref<Eigen::MatrixXd> dJ) const {
  require_size("the Jacobian's derivative", dJ.rows(), dJ.cols(), task_size(), dof());
  if (task_has_euler_) [[unlikely]] {
    // d(T^-1 w_i)/dq_k = T^-1 dw_i/dq_k - T^-1 (dT/dq_k) T^-1 w_i, dT/dq_k = dT/dpitch pitch_k +
    // dT/dyaw yaw_k, (roll_k, pitch_k, yaw_k) = T^-1 w_k, the Euler rates of column k.
    Eigen::Matrix3d Tinv;
    euler_inverse(Tinv);
    const Eigen::Vector3d e = euler_angles();
    const double cp = std::cos(e(1)), sp = std::sin(e(1)), cy = std::cos(e(2)), sy = std::sin(e(2));
    const Eigen::Vector3d rates = Tinv * joint_column(k).tail<3>();
    Eigen::Matrix3d dT_dpitch, dT_dyaw;
    dT_dpitch << -cy * sp, 0, 0, -sy * sp, 0, 0, -cp, 0, 0;
    dT_dyaw << -sy * cp, -cy, 0, cy * cp, -sy, 0, 0, 0, 0;
    const Eigen::Matrix3d dTinv = -Tinv * (dT_dpitch * rates(1) + dT_dyaw * rates(2)) * Tinv;
    for (int i = 0; i < dof(); ++i) {
      const Twist d = joint_column_derivative(i, k);
      Eigen::Matrix<double, 9, 1> extended;
      extended << d, Tinv * d.tail<3>() + dTinv * joint_column(i).tail<3>();
      for (int r = 0; r < task_size(); ++r) dJ(r, i) = extended(twist_rows_[r]);
    }
    return;
  }
  for (int i = 0; i < dof(); ++i) put_task_rows(joint_column_derivative(i, k), &dJ(0, i));
}

void Kinematics::geometric_jacobian_derivative(int k, Eigen::Ref<Eigen::MatrixXd> dJ) const {
  require_size("the geometric Jacobian's derivative", dJ.rows(), dJ.cols(), 6, dof());
  for (int i = 0; i < dof(); ++i) dJ.col(i) = joint_column_derivative(i, k);
}

double Kinematics::manipulability() const {
  jacobian(jacobian_);
  return robot::manipulability(jacobian_);
}

// ---------------------------------------------------------------------------------------------
// Inverses

double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  if (J.rows() > kMaxTaskRows) throw std::invalid_argument("manipulability: J has more than 6 rows");
  TaskSquareMatrix JJt(J.rows(), J.rows());
  JJt.noalias() = J * J.transpose();
  return std::sqrt(std::max(0.0, JJt.determinant()));
}

JacobianInverse::JacobianInverse(int rows, int cols, double damping)
    : rows_(rows),
      cols_(cols),
      damping_(damping),
      J_(rows, cols),
      svd_(rows, cols, Eigen::ComputeThinU | Eigen::ComputeThinV) {
  if (rows < 1 || rows > kMaxTaskRows || cols < 1 || cols > kMaxJoints)
    throw Error("a " + std::to_string(rows) + "x" + std::to_string(cols) + " Jacobian is not supported", {},
                "up to " + std::to_string(kMaxTaskRows) + " rows and " + std::to_string(kMaxJoints) + " columns");
  if (!(damping >= 0) || !std::isfinite(damping))
    throw Error("damping " + six_digits(damping) + " is negative or not finite", {},
                "damping lambda is >= 0 (0: the plain pseudo-inverse)");
}

void JacobianInverse::compute(const Eigen::Ref<const Eigen::MatrixXd>& J, Eigen::Ref<Eigen::MatrixXd> Jinv) {
  require_size("J", J.rows(), J.cols(), rows_, cols_);
  require_size("the inverse", Jinv.rows(), Jinv.cols(), cols_, rows_);
  J_ = J;
  svd_.compute(J_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sigma = svd_.singularValues();
  const double tolerance = std::max(rows_, cols_) * std::numeric_limits<double>::epsilon() * sigma(0);
  Jinv.setZero();
  for (Eigen::Index k = 0; k < sigma.size(); ++k) {
    const double weight = damping_ > 0 ? sigma(k) / (sigma(k) * sigma(k) + damping_ * damping_)
                          : sigma(k) > tolerance ? 1 / sigma(k)
                                                 : 0.0;
    if (weight != 0) Jinv.noalias() += (weight * svd_.matrixV().col(k)) * svd_.matrixU().col(k).transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// Null space

Objective objective_from_name(const std::string& name) {
  const auto found = std::find(kObjectiveNames.begin(), kObjectiveNames.end(), name);
  if (found == kObjectiveNames.end())
    throw Error("unknown objective '" + name + "'", {}, did_you_mean(name, kObjectiveNames));
  return static_cast<Objective>(found - kObjectiveNames.begin());
}

NullSpace::NullSpace(const Robot& robot, Objective objective, double k0, Task task)
    : objective_(objective),
      k0_(k0),
      n_(robot.dof()),
      middle_(robot.dof()),
      range_(robot.dof()),
      kinematics_(robot, objective == Objective::Manipulability ? std::move(task) : default_task()),
      J_(kinematics_.task_size(), robot.dof()),
      dJ_(kinematics_.task_size(), robot.dof()),
      weights_(kinematics_.task_size(), robot.dof()),
      JJt_(kinematics_.task_size(), kinematics_.task_size()),
      llt_(kinematics_.task_size()),
      grad_(robot.dof()),
      Jgrad_(kinematics_.task_size()) {
  if (!(k0 >= 0) || !std::isfinite(k0))
    throw Error("k0 " + six_digits(k0) + " is negative or not finite", {}, "k0 >= 0; 0 turns the term off");
  if (objective != Objective::JointLimits) return;
  for (int i = 0; i < n_; ++i) {
    const Joint& joint = robot.joints[i];
    if (!std::isfinite(joint.q_min) || !std::isfinite(joint.q_max))
      throw Error("objective 'joint_limits' needs finite limits, and " + robot_label(robot) + ", joint " +
                      std::to_string(i + 1) + " has " +
                      (joint.has_limits ? "limits [" + six_digits(joint.q_min) + ", " + six_digits(joint.q_max) + "]"
                                        : std::string("no 'limits'")),
                  {}, "give every joint finite 'limits' [min, max] in the robot, or use 'manipulability'");
    if (!(joint.q_max > joint.q_min))
      throw Error("objective 'joint_limits' needs a range of positive width, and " + robot_label(robot) +
                      ", joint " + std::to_string(i + 1) + " has limits [" + six_digits(joint.q_min) + ", " +
                      six_digits(joint.q_max) + "]",
                  {}, "give every joint 'limits' [min, max] with min < max");
    middle_(i) = (joint.q_min + joint.q_max) / 2;
    range_(i) = joint.q_max - joint.q_min;
  }
}

double NullSpace::manipulability_at(const Eigen::Ref<const Eigen::VectorXd>& q) {
  kinematics_.update(q);
  kinematics_.jacobian(J_);
  return manipulability(J_);
}

double NullSpace::value(const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_size("q", q.rows(), q.cols(), n_, 1);
  if (objective_ == Objective::Manipulability) return manipulability_at(q);
  return -((q - middle_).cwiseQuotient(range_)).squaredNorm() / (2.0 * n_);
}

double NullSpace::gradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> grad) {
  require_size("the gradient", grad.rows(), grad.cols(), n_, 1);
  if (objective_ == Objective::JointLimits) {
    grad = -(q - middle_).cwiseQuotient(range_.cwiseProduct(range_)) / n_;
    return value(q);
  }
  // dw/dq_k = w tr(J^T (J J^T)^-1 dJ/dq_k) = w <(J J^T)^-1 J, dJ/dq_k>  (Frobenius product)
  const double w = value(q);  // and J_ at q
  JJt_.noalias() = J_ * J_.transpose();
  llt_.compute(JJt_);
  if (w == 0 || llt_.info() != Eigen::Success) {
    grad.setZero();  // at a singularity w has a kink: no gradient
    return w;
  }
  weights_ = J_;
  llt_.solveInPlace(weights_);
  for (int k = 0; k < n_; ++k) {
    kinematics_.jacobian_derivative(k, dJ_);
    grad(k) = w * weights_.cwiseProduct(dJ_).sum();
  }
  return w;
}

double NullSpace::compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& J,
                          const Eigen::Ref<const Eigen::MatrixXd>& Jpinv, Eigen::Ref<Eigen::VectorXd> qdot0) {
  require_size("J", J.rows(), J.cols(), J.rows(), n_);
  require_size("Jpinv", Jpinv.rows(), Jpinv.cols(), n_, J.rows());
  require_size("qdot0", qdot0.rows(), qdot0.cols(), n_, 1);
  if (J.rows() > kMaxTaskRows) throw std::invalid_argument("J has more than 6 rows");
  if (k0_ == 0) {
    qdot0.setZero();
    return value(q);
  }
  const double w = gradient(q, grad_);
  grad_ *= k0_;
  // (I - Jpinv J) g = g - Jpinv (J g)
  Jgrad_.resize(J.rows());
  Jgrad_.noalias() = J * grad_;
  qdot0 = grad_;
  qdot0.noalias() -= Jpinv * Jgrad_;
  return w;
}

}  // namespace blockrun::robot
