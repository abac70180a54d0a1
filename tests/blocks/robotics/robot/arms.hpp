// Robots for the dynamics tests, built directly as structs (no JSON parser involved).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "blocks/robotics/robot/robot.hpp"

namespace blockrun::robot::test {

// The two-link planar arm of Siciliano et al. sec. 7.3.2 (no motors): link lengths a1, a2, the
// com of link i at distance l_i from joint i's axis along the link, I_li the inertia about the
// axis through the com parallel to z. Moving in a vertical plane: gravity along -y of the base.
struct TwoLink {
  double a1 = 1.0, a2 = 0.8;
  double l1 = 0.45, l2 = 0.35;
  double m1 = 5.0, m2 = 3.0;
  double I1 = 0.42, I2 = 0.17;
  double g = 9.81;

  Robot robot() const {
    Robot r;
    r.name = "two_link";
    r.gravity = Eigen::Vector3d(0, -g, 0);
    Joint j1, j2;
    j1.a = a1;
    j2.a = a2;
    j1.mass = m1;
    j2.mass = m2;
    // Standard DH: frame i sits at the link's far end, so the com is at l_i - a_i along x_i.
    j1.com = Eigen::Vector3d(l1 - a1, 0, 0);
    j2.com = Eigen::Vector3d(l2 - a2, 0, 0);
    // Only Izz matters for planar motion; the other entries (products of inertia included) are
    // there to check that they do not leak into the planar torques.
    j1.inertia << 0.05, 0.01, -0.02,  //
        0.01, 0.40, 0.03,             //
        -0.02, 0.03, I1;
    j2.inertia << 0.02, -0.004, 0.006,  //
        -0.004, 0.15, -0.01,            //
        0.006, -0.01, I2;
    j1.has_inertia = j2.has_inertia = true;
    r.joints = {j1, j2};
    return r;
  }
};

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond qn(n(rng), n(rng), n(rng), n(rng));
  return qn.normalized().toRotationMatrix();
}

// A physically valid, non-diagonal inertia tensor: principal moments that satisfy the triangle
// inequality, rotated by a random rotation.
inline Eigen::Matrix3d random_inertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.01, 0.3);
  const double x = u(rng), y = u(rng), z = u(rng);
  Eigen::Vector3d principal(y + z, x + z, x + y);
  const Eigen::Matrix3d R = random_rotation(rng);
  return R * principal.asDiagonal() * R.transpose();
}

// A spatial arm with random DH parameters, non-zero alphas, scales and offsets, offset coms and
// non-diagonal inertias. Joint 2 (0-based), when n > 2, is prismatic, and so is every 5th
// after it; `prismatic` false gives an all-revolute arm.
inline Robot random_arm(int n, unsigned seed, Convention convention, bool prismatic = true,
                        bool with_base = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-M_PI, M_PI), mass(0.5, 4.0),
      com(-0.2, 0.2), off(-0.5, 0.5);
  const double scales[] = {1.0, -1.0, 0.5, 2.0, 1.5};
  Robot r;
  r.name = "random";
  r.convention = convention;
  if (with_base) {
    r.base.linear() = random_rotation(rng);
    r.base.translation() = Eigen::Vector3d(0.3, -0.2, 1.0);
  }
  r.tool.translation() = Eigen::Vector3d(0, 0, 0.1);
  for (int i = 0; i < n; ++i) {
    Joint j;
    j.type = (prismatic && n > 2 && i % 5 == 2) ? JointType::Prismatic : JointType::Revolute;
    j.a = len(rng);
    j.alpha = ang(rng);
    if (j.type == JointType::Revolute) {
      j.d = len(rng);
    } else {
      j.theta = ang(rng);
    }
    j.scale = scales[i % 5];
    j.offset = off(rng);
    j.mass = mass(rng);
    j.com = Eigen::Vector3d(com(rng), com(rng), com(rng));
    j.inertia = random_inertia(rng);
    j.has_inertia = true;
    r.joints.push_back(j);
  }
  return r;
}

inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

}  // namespace blockrun::robot::test
