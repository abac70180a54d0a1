// Rigid-body dynamics of a serial chain, DH or axis joints (docs/diagram-format.md#45-robotics and #5-robots, #51-urdf-robots):
//
//   tau = B(q) qdd + C(q, qd) qd + G(q) = B(q) qdd + h(q, qd)
//
// A plain library, no blocks. Conventions, all taken from robot.hpp:
//  - joint i's variable is theta_i = scale_i*q_i + offset_i (revolute) or d_i = scale_i*q_i +
//    offset_i (prismatic); every quantity here is with respect to q, so generalised forces carry
//    the factor scale_i (tau_i = scale_i * torque-or-force about/along the joint axis);
//  - link i is the body joint i moves; its mass m_i, centre of mass c_i and inertia I_i (about
//    c_i) are given in frame i, the frame after A_i (standard DH: at the link's far end;
//    modified DH: on joint i's axis; axis joints (URDF): the link frame, on joint i's axis, where
//    A_i = origin_i Motion(axis_i): R = R_o Rot(axis, theta), p = p_o (revolute) or R = R_o,
//    p = p_o + d R_o axis (prismatic), u_i = axis_i; the recursions below are then the modified
//    DH ones);
//  - the chain starts at `base` (frame 0 = base frame), `gravity` is given in the world frame and
//    is expressed in frame 0 as g0 = R_base^T g; `tool` carries no mass and has no effect here.
//
// Performance: a Dynamics object is built once from a Robot and owns all its workspace (fixed-size
// Eigen vectors/matrices per link, preallocated dynamic vectors/matrices and the Cholesky
// factorisation). After construction no method allocates on the heap, provided the outputs are
// of the right size (n, or n x n, n = dof()); inputs and outputs are Eigen::Ref, so plain
// VectorXd/MatrixXd, blocks and Maps of contiguous memory all work without copies. The methods
// are not const (they use the workspace): use one Dynamics object per thread.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "blocks/robotics/robot/robot.hpp"

namespace blockrun::robot {

// The transform A_i = [R p; 0 1] from DH frame i-1 to DH frame i for one joint's parameters
// (theta and d already include the joint variable):
//   standard: A = Rotz(theta) Transz(d) Transx(a) Rotx(alpha)
//             R = Rz(theta) Rx(alpha),  p = [a cos(theta), a sin(theta), d]
//   modified: A = Rotx(alpha) Transx(a) Rotz(theta) Transz(d)   (a, alpha are Craig's a_{i-1},
//             alpha_{i-1})   R = Rx(alpha) Rz(theta),  p = [a, -d sin(alpha), d cos(alpha)]
void dh_transform(Convention convention, double a, double alpha, double d, double theta,
                  Eigen::Matrix3d& R, Eigen::Vector3d& p);

class Dynamics {
 public:
  using VectorRef = Eigen::Ref<Eigen::VectorXd>;
  using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
  using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

  // Which code runs the recursions. Fixed (the default): for chains of 1 to 6 joints, code
  // compiled for that number of joints and that convention (loop bounds known, no test of the
  // convention per link, the per-link values on plain doubles); longer chains run the general
  // code. General: the Eigen code for any chain, which tests compare the fixed-size code with.
  // Both make the same floating-point operations in the same order, so the same numbers to the
  // bit.
  enum class Path { Fixed, General };

  // Copies what it needs from the robot (the Robot may be destroyed afterwards) and allocates
  // the workspace. Links without inertia data are massless.
  explicit Dynamics(const Robot& robot, Path path = Path::Fixed);

  int dof() const { return n_; }

  // Inverse dynamics by the recursive Newton-Euler algorithm (Luh, Walker and Paul; Siciliano
  // et al. sec. 7.5), O(n), in link frames:
  //   forward, i = 1..n, with R_i, p_i from A_i, u_i joint i's axis in frame i, r_i = R_i^T p_i:
  //     w_i  = R_i^T w_{i-1} + thetad_i u_i                                      (revolute)
  //     wd_i = R_i^T wd_{i-1} + (R_i^T w_{i-1}) x thetad_i u_i + thetadd_i u_i
  //     a_i  = R_i^T a_{i-1} + wd_* x r_i + w_* x (w_* x r_i)
  //            [+ 2 w_i x dd_i u_i + ddd_i u_i  (prismatic, where w_i = R_i^T w_{i-1})]
  //       (w_* = w_i for standard DH, whose joint axis passes through o_{i-1};
  //        w_* = R_i^T w_{i-1} for modified DH, whose joint axis passes through o_i)
  //     a_ci = a_i + wd_i x c_i + w_i x (w_i x c_i),   a_0 = -g0 (gravity as a base acceleration)
  //   backward, i = n..1 (f_i, n_i: wrench of link i-1 on link i about o_i, in frame i):
  //     f_i = R_{i+1} f_{i+1} + m_i a_ci
  //     n_i = R_{i+1} n_{i+1} + p_{i+1} x R_{i+1} f_{i+1} + c_i x m_i a_ci
  //           + I_i wd_i + w_i x (I_i w_i)
  //     tau_i = scale_i * u_i . (n_i + r_i x f_i)   (standard revolute: moment about o_{i-1})
  //     tau_i = scale_i * u_i . n_i                 (modified revolute)
  //     tau_i = scale_i * u_i . f_i                 (prismatic)
  //   tau = B(q) qdd + C(q, qd) qd + G(q).
  void inverse_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                        const ConstVectorRef& qdd, VectorRef tau);

  // h(q, qd) = C(q, qd) qd + G(q) = RNEA(q, qd, 0).
  void nonlinear_effects(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef h);

  // G(q) = RNEA(q, 0, 0): the joint torques that hold the arm still against gravity (G = dU/dq).
  void gravity_torques(const ConstVectorRef& q, VectorRef g);

  // C(q, qd) qd = RNEA(q, qd, 0) with zero gravity: centrifugal and Coriolis torques.
  void coriolis_torques(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef c);

  // B(q), the symmetric positive definite joint-space inertia matrix, by the composite-rigid-body
  // algorithm (Featherstone, "Rigid Body Dynamics Algorithms", sec. 6.2), O(n^2):
  //   composite inertia of links i..n about o_i in frame i, as (mass M, first moment h = M c,
  //   rotational inertia J about o_i):  K_i = link_i + X_{i+1}^* K_{i+1} X_{i+1}, where moving
  //   (M, h, J) from frame i+1 to frame i by (R, p) gives
  //     h' = R h + M p,  J' = R J R^T - [Rh]x[p]x - [p]x[Rh]x - M [p]x[p]x;
  //   joint i's motion subspace, a spatial velocity at o_i in frame i (scaled by scale_i):
  //     S_i = s_i [u_i; u_i x r_i] (standard revolute), s_i [u_i; 0] (modified revolute),
  //           s_i [0; u_i] (prismatic);
  //   F = K_i S_i = (J w + h x v,  M v + w x h) for S_i = (w, v);
  //   B_ii = S_i . F, then F is carried down the chain (f' = R f, n' = R n + p x f') and
  //   B_ji = B_ij = S_j . F for j = i-1..1.
  void inertia_matrix(const ConstVectorRef& q, MatrixRef B);

  // B(q) and h(q, qd) together, the joints' transforms computed once for both: the same numbers
  // as inertia_matrix(q, B) and nonlinear_effects(q, qd, h), at the cost of one of them less.
  void inertia_and_effects(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef B, VectorRef h);
  // The same on plain arrays whose sizes the caller has made dof() (q, qd, h) and dof() x dof()
  // (B, column-major): no size to test, no Ref to build (a dynamics block's call per evaluation).
  void inertia_and_effects(const double* q, const double* qd, double* B, double* h) {
    (this->*kernels_.inertia_and_effects)(q, qd, B, n_, h);
  }

  // The Coriolis/centrifugal matrix built from the Christoffel symbols of B,
  //   C_ij = sum_k c_ijk qd_k,  c_ijk = 1/2 (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i),
  // the one for which dB/dt - 2C is skew-symmetric and C(q, qd) qd = h(q, qd) - G(q).
  // Computed exactly (no finite differences): c_i(x, y) = sum_jk c_ijk x_j y_k is the symmetric
  // bilinear form whose quadratic form is the zero-gravity RNEA, c(x, x) = RNEA_0(q, x, 0), so by
  // polarisation column j of C is
  //   C e_j = c(e_j, qd) = 1/4 [RNEA_0(q, qd + e_j, 0) - RNEA_0(q, qd - e_j, 0)].
  // 2n RNEA passes, O(n^2). For analysis and tests; simulation needs only h.
  void coriolis_matrix(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef C);

  // Forward dynamics qdd = B(q)^-1 (tau - h(q, qd)): B by CRBA, h by RNEA, and a Cholesky (LLT)
  // solve, no inversion. Throws blockrun::Error (RunFailed) if B is not positive definite
  // (a chain whose links carry no mass or inertia about some joint's motion).
  void forward_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                        const ConstVectorRef& tau, VectorRef qdd);

  // Kinetic energy T = sum_i 1/2 m_i |v_ci|^2 + 1/2 w_i . I_i w_i, from the link velocities of
  // a forward recursion (v_ci the com velocity), so independent of B; equals 1/2 qd^T B qd.
  double kinetic_energy(const ConstVectorRef& q, const ConstVectorRef& qd);

  // Potential energy U = - sum_i m_i g . p_ci, p_ci the world position of link i's centre of
  // mass (base included), zero at the world origin. G(q) = dU/dq.
  double potential_energy(const ConstVectorRef& q);

  // T + U.
  double total_energy(const ConstVectorRef& q, const ConstVectorRef& qd) {
    return kinetic_energy(q, qd) + potential_energy(q);
  }

 private:
  struct Link {
    bool prismatic = false;
    // Convention::Axis: A_i = origin * Motion(axis, x), the joint's axis through o_i (as modified DH)
    Eigen::Matrix3d origin_R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d origin_p = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
    double a = 0, cos_alpha = 1, sin_alpha = 0, d = 0, theta = 0, scale = 1, offset = 0;
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  // mass * com
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       // about the com
    Eigen::Matrix3d inertia_o = Eigen::Matrix3d::Zero();     // about the frame origin
  };
  // Per-link workspace: fixed-size, so std::vector<Work> is allocated once, in the constructor.
  struct Work {
    Eigen::Matrix3d R;    // rotation of A_i (frame i to frame i-1)
    Eigen::Vector3d p;    // o_i in frame i-1
    Eigen::Vector3d r;    // o_i - o_{i-1} in frame i (R^T p)
    Eigen::Vector3d u;    // joint axis in frame i
    Eigen::Vector3d w, wd, a;  // angular velocity, angular acceleration, acceleration of o_i
    Eigen::Vector3d f, n;      // wrench of link i-1 on link i, about o_i, frame i
    // CRBA: composite inertia (mass, first moment, rotational inertia about o_i).
    double Mc;
    Eigen::Vector3d hc;
    Eigen::Matrix3d Jc;
    Eigen::Vector3d Sw, Sv;    // motion subspace (angular, linear at o_i)
  };

  // An axis joint's (URDF's) transform for its variable x, into w (R, p, r, u): frame i's origin
  // lies on the axis, so the modified-DH recursions apply. Both codes below use it.
  static void axis_joint_transform(const Link& l, double x, Work& w);
  // The general code, any n: the transforms A_i(q_i) into work_ (q has n elements).
  void update_transforms(const double* q);
  // RNEA on the transforms from update_transforms(); qd/qdd may be null (zero); tau has n.
  void rnea(const double* qd, const double* qdd, bool with_gravity, double* tau);
  // CRBA on the transforms, into B (column-major, column j at B + j * stride).
  void crba(double* B, Eigen::Index stride);

  // The same three for N joints and convention C, operation for operation.
  template <int N, Convention C>
  void update_transforms_fixed(const double* q);
  template <int N, Convention C>
  void rnea_fixed(const double* qd, const double* qdd, bool with_gravity, double* tau);
  template <int N, Convention C>
  void crba_fixed(double* B, Eigen::Index stride);
  // update_transforms, crba and rnea(qd, null, with gravity) in one call.
  void inertia_and_effects_general(const double* q, const double* qd, double* B, Eigen::Index stride, double* h);
  template <int N, Convention C>
  void inertia_and_effects_fixed(const double* q, const double* qd, double* B, Eigen::Index stride, double* h);

  // The code chosen at construction (Path, n, convention).
  struct Kernels {
    void (Dynamics::*transforms)(const double* q);
    void (Dynamics::*rnea)(const double* qd, const double* qdd, bool with_gravity, double* tau);
    void (Dynamics::*crba)(double* B, Eigen::Index stride);
    void (Dynamics::*inertia_and_effects)(const double* q, const double* qd, double* B, Eigen::Index stride,
                                          double* h);
  };
  template <int N, Convention C>
  static Kernels fixed_kernels();
  template <Convention C>
  static Kernels kernels_for(int n);
  void transforms(const ConstVectorRef& q);
  void run_rnea(const double* qd, const double* qdd, bool with_gravity, double* tau) {
    (this->*kernels_.rnea)(qd, qdd, with_gravity, tau);
  }
  void run_crba(double* B, Eigen::Index stride) { (this->*kernels_.crba)(B, stride); }

  int n_ = 0;
  Convention convention_ = Convention::Standard;
  Eigen::Matrix3d base_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_world_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity0_ = Eigen::Vector3d::Zero();  // in frame 0
  std::vector<Link> links_;
  std::vector<Work> work_;
  Eigen::VectorXd v1_, v2_;  // scratch vectors, size n
  Eigen::MatrixXd B_;        // scratch matrix, n x n
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Kernels kernels_;
};

}  // namespace blockrun::robot
