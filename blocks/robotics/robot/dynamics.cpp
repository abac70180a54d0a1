// Rigid-body dynamics of serial DH chains: RNEA, CRBA, Christoffel C, forward dynamics, energy.
// The equations are in dynamics.hpp, next to each function.
#include "blocks/robotics/robot/dynamics.hpp"

#include <cmath>
#include <string>

#include "blocks/robotics/robot/kinematics.hpp"
#include "engine/error.hpp"

namespace blockrun::robot {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// [a]x [b]x = b a^T - (a . b) I
inline Matrix3d cross_cross(const Vector3d& a, const Vector3d& b) {
  Matrix3d m = b * a.transpose();
  m.diagonal().array() -= a.dot(b);
  return m;
}

void check_size(const char* what, Eigen::Index got, int n) {
  if (got != n) {
    throw Error(std::string("dynamics: ") + what + " has " + std::to_string(got) +
                    " elements, the robot has " + std::to_string(n) + " joints",
                {}, {}, Error::Kind::RunFailed);
  }
}

void check_size(const char* what, Eigen::Index rows, Eigen::Index cols, int n) {
  if (rows != n || cols != n) {
    throw Error(std::string("dynamics: ") + what + " is " + std::to_string(rows) + "x" +
                    std::to_string(cols) + ", expected " + std::to_string(n) + "x" +
                    std::to_string(n),
                {}, {}, Error::Kind::RunFailed);
  }
}

}  // namespace

namespace {

// dh_transform with alpha's cosine and sine given (they are constant per joint).
inline void dh_transform_cs(Convention convention, double a, double ca, double sa, double d,
                            double theta, Matrix3d& R, Vector3d& p) {
  const double ct = std::cos(theta), st = std::sin(theta);
  if (convention == Convention::Standard) {
    R << ct, -st * ca, st * sa,  //
        st, ct * ca, -ct * sa,   //
        0, sa, ca;
    p << a * ct, a * st, d;
  } else {
    R << ct, -st, 0,       //
        st * ca, ct * ca, -sa,  //
        st * sa, ct * sa, ca;
    p << a, -d * sa, d * ca;
  }
}

}  // namespace

void dh_transform(Convention convention, double a, double alpha, double d, double theta,
                  Matrix3d& R, Vector3d& p) {
  dh_transform_cs(convention, a, std::cos(alpha), std::sin(alpha), d, theta, R, p);
}

Dynamics::Dynamics(const Robot& robot)
    : n_(robot.dof()),
      convention_(robot.convention),
      base_R_(robot.base.linear()),
      base_p_(robot.base.translation()),
      gravity_world_(robot.gravity),
      gravity0_(robot.base.linear().transpose() * robot.gravity),
      links_(robot.joints.size()),
      work_(robot.joints.size()),
      v1_(Eigen::VectorXd::Zero(n_)),
      v2_(Eigen::VectorXd::Zero(n_)),
      B_(Eigen::MatrixXd::Zero(n_, n_)),
      llt_(n_) {
  for (int i = 0; i < n_; ++i) {
    const Joint& j = robot.joints[static_cast<std::size_t>(i)];
    Link& l = links_[static_cast<std::size_t>(i)];
    l.prismatic = j.type == JointType::Prismatic;
    l.a = j.a;
    l.cos_alpha = std::cos(j.alpha);
    l.sin_alpha = std::sin(j.alpha);
    l.d = j.d;
    l.theta = j.theta;
    l.scale = j.scale;
    l.offset = j.offset;
    l.origin_R = j.origin.linear();
    l.origin_p = j.origin.translation();
    l.axis = j.axis;
    l.mass = j.mass;
    l.com = j.com;
    l.first_moment = j.mass * j.com;
    // Symmetrised, so an inertia typed with a rounding asymmetry still gives a symmetric B.
    l.inertia = 0.5 * (j.inertia + j.inertia.transpose());
    l.inertia_o = l.inertia - j.mass * cross_cross(j.com, j.com);  // parallel axis theorem
  }
}

void Dynamics::update_transforms(const ConstVectorRef& q) {
  check_size("q", q.size(), n_);
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const double x = l.scale * q[i] + l.offset;
    // As in kinematics.cpp: the joint's variable replaces its DH field (theta for a revolute
    // joint, d for a prismatic one), which robot.hpp fixes at 0.
    if (convention_ == Convention::Axis) {
      // Frame i's origin lies on the axis and u_i = axis: the modified-DH recursions apply.
      if (l.prismatic) {
        w.R = l.origin_R;
        w.p = l.origin_p + x * (l.origin_R * l.axis);
      } else {
        w.R.noalias() = l.origin_R * axis_rotation(l.axis, x);
        w.p = l.origin_p;
      }
      w.r.noalias() = w.R.transpose() * w.p;
      w.u = l.axis;
      continue;
    }
    const double theta = l.prismatic ? l.theta : x;
    const double d = l.prismatic ? x : l.d;
    dh_transform_cs(convention_, l.a, l.cos_alpha, l.sin_alpha, d, theta, w.R, w.p);
    w.r.noalias() = w.R.transpose() * w.p;
    if (convention_ == Convention::Standard) {
      w.u = w.R.row(2).transpose();  // z_{i-1} in frame i: R^T e_z
    } else {
      w.u = Vector3d::UnitZ();  // z_i
    }
  }
}

void Dynamics::rnea(const double* qd, const double* qdd, bool with_gravity, VectorRef tau) {
  const bool standard = convention_ == Convention::Standard;
  Vector3d w_prev = Vector3d::Zero(), wd_prev = Vector3d::Zero();
  Vector3d a_prev = with_gravity ? Vector3d(-gravity0_) : Vector3d::Zero();
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    Work& k = work_[static_cast<std::size_t>(i)];
    const double xd = qd ? l.scale * qd[i] : 0.0;
    const double xdd = qdd ? l.scale * qdd[i] : 0.0;
    const Vector3d wp = k.R.transpose() * w_prev;
    const Vector3d wdp = k.R.transpose() * wd_prev;
    const Vector3d ap = k.R.transpose() * a_prev;
    if (!l.prismatic) {
      k.w = wp + xd * k.u;
      k.wd = wdp + wp.cross(xd * k.u) + xdd * k.u;
      if (standard) {
        k.a = ap + k.wd.cross(k.r) + k.w.cross(k.w.cross(k.r));
      } else {
        k.a = ap + wdp.cross(k.r) + wp.cross(wp.cross(k.r));
      }
    } else {
      k.w = wp;
      k.wd = wdp;
      k.a = ap + k.wd.cross(k.r) + k.w.cross(k.w.cross(k.r)) + (2.0 * xd) * k.w.cross(k.u) +
            xdd * k.u;
    }
    // The link's own Newton-Euler wrench, about o_i.
    const Vector3d ac = k.a + k.wd.cross(l.com) + k.w.cross(k.w.cross(l.com));
    k.f = l.mass * ac;
    k.n = l.com.cross(k.f) + l.inertia * k.wd + k.w.cross(l.inertia * k.w);
    w_prev = k.w;
    wd_prev = k.wd;
    a_prev = k.a;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    Work& k = work_[static_cast<std::size_t>(i)];
    if (i + 1 < n_) {
      const Work& c = work_[static_cast<std::size_t>(i + 1)];
      const Vector3d fc = c.R * c.f;
      k.f += fc;
      k.n += c.R * c.n + c.p.cross(fc);
    }
    double t;
    if (l.prismatic) {
      t = k.u.dot(k.f);
    } else if (standard) {
      t = k.u.dot(k.n + k.r.cross(k.f));
    } else {
      t = k.u.dot(k.n);
    }
    tau[i] = l.scale * t;
  }
}

void Dynamics::crba(MatrixRef B) {
  const bool standard = convention_ == Convention::Standard;
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    Work& k = work_[static_cast<std::size_t>(i)];
    k.Mc = l.mass;
    k.hc = l.first_moment;
    k.Jc = l.inertia_o;
    if (l.prismatic) {
      k.Sw.setZero();
      k.Sv = l.scale * k.u;
    } else {
      k.Sw = l.scale * k.u;
      if (standard) {
        k.Sv = k.Sw.cross(k.r);
      } else {
        k.Sv.setZero();
      }
    }
  }
  // Composite inertias, from the tip down: K_{i-1} += X_i^* K_i X_i.
  for (int i = n_ - 1; i >= 1; --i) {
    const Work& c = work_[static_cast<std::size_t>(i)];
    Work& k = work_[static_cast<std::size_t>(i - 1)];
    const Vector3d hr = c.R * c.hc;
    k.Mc += c.Mc;
    k.hc += hr + c.Mc * c.p;
    Matrix3d J = c.R * c.Jc * c.R.transpose();
    // - [hr]x[p]x - [p]x[hr]x - M [p]x[p]x
    const double hp = hr.dot(c.p);
    J -= c.p * hr.transpose() + hr * c.p.transpose() + c.Mc * (c.p * c.p.transpose());
    J.diagonal().array() += 2.0 * hp + c.Mc * c.p.squaredNorm();
    k.Jc += J;
  }
  for (int i = 0; i < n_; ++i) {
    const Work& k = work_[static_cast<std::size_t>(i)];
    Vector3d n = k.Jc * k.Sw + k.hc.cross(k.Sv);
    Vector3d f = k.Mc * k.Sv + k.Sw.cross(k.hc);
    B(i, i) = k.Sw.dot(n) + k.Sv.dot(f);
    for (int j = i; j >= 1; --j) {
      const Work& c = work_[static_cast<std::size_t>(j)];
      const Work& pj = work_[static_cast<std::size_t>(j - 1)];
      f = c.R * f;
      n = c.R * n + c.p.cross(f);
      const double b = pj.Sw.dot(n) + pj.Sv.dot(f);
      B(i, j - 1) = b;
      B(j - 1, i) = b;
    }
  }
}

void Dynamics::inverse_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                                const ConstVectorRef& qdd, VectorRef tau) {
  check_size("qd", qd.size(), n_);
  check_size("qdd", qdd.size(), n_);
  check_size("tau", tau.size(), n_);
  update_transforms(q);
  rnea(qd.data(), qdd.data(), true, tau);
}

void Dynamics::nonlinear_effects(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef h) {
  check_size("qd", qd.size(), n_);
  check_size("h", h.size(), n_);
  update_transforms(q);
  rnea(qd.data(), nullptr, true, h);
}

void Dynamics::gravity_torques(const ConstVectorRef& q, VectorRef g) {
  check_size("G", g.size(), n_);
  update_transforms(q);
  rnea(nullptr, nullptr, true, g);
}

void Dynamics::coriolis_torques(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef c) {
  check_size("qd", qd.size(), n_);
  check_size("C*qd", c.size(), n_);
  update_transforms(q);
  rnea(qd.data(), nullptr, false, c);
}

void Dynamics::inertia_matrix(const ConstVectorRef& q, MatrixRef B) {
  check_size("B", B.rows(), B.cols(), n_);
  update_transforms(q);
  crba(B);
}

void Dynamics::inertia_and_effects(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef B, VectorRef h) {
  check_size("B", B.rows(), B.cols(), n_);
  check_size("qd", qd.size(), n_);
  check_size("h", h.size(), n_);
  update_transforms(q);
  crba(B);  // reads the transforms only; rnea neither reads nor writes what crba writes
  rnea(qd.data(), nullptr, true, h);
}

void Dynamics::coriolis_matrix(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef C) {
  check_size("qd", qd.size(), n_);
  check_size("C", C.rows(), C.cols(), n_);
  update_transforms(q);
  // c(a e_j, qd) = a c(e_j, qd): a step of qd's own size keeps the polarisation well conditioned.
  double step = n_ > 0 ? qd.cwiseAbs().maxCoeff() : 1.0;
  if (!(step > 0) || !std::isfinite(step)) step = 1.0;
  for (int j = 0; j < n_; ++j) {
    v1_ = qd;
    v1_[j] += step;
    rnea(v1_.data(), nullptr, false, C.col(j));
    v1_[j] = qd[j] - step;
    rnea(v1_.data(), nullptr, false, v2_);
    C.col(j) = (0.25 / step) * (C.col(j) - v2_);
  }
}

void Dynamics::forward_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                                const ConstVectorRef& tau, VectorRef qdd) {
  check_size("qd", qd.size(), n_);
  check_size("tau", tau.size(), n_);
  check_size("qdd", qdd.size(), n_);
  update_transforms(q);
  crba(B_);
  rnea(qd.data(), nullptr, true, v1_);
  llt_.compute(B_);
  if (llt_.info() != Eigen::Success) {
    throw Error("dynamics: the joint-space inertia matrix B(q) is not positive definite",
                {}, "every joint must move some mass or inertia (give the links mass/inertia)",
                Error::Kind::RunFailed);
  }
  qdd = tau - v1_;
  llt_.solveInPlace(qdd);
}

double Dynamics::kinetic_energy(const ConstVectorRef& q, const ConstVectorRef& qd) {
  check_size("qd", qd.size(), n_);
  update_transforms(q);
  const bool standard = convention_ == Convention::Standard;
  Vector3d w_prev = Vector3d::Zero(), v_prev = Vector3d::Zero();
  double T = 0;
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    const Work& k = work_[static_cast<std::size_t>(i)];
    const double xd = l.scale * qd[i];
    const Vector3d wp = k.R.transpose() * w_prev;
    const Vector3d vp = k.R.transpose() * v_prev;
    Vector3d w, v;
    if (!l.prismatic) {
      w = wp + xd * k.u;
      v = vp + (standard ? w : wp).cross(k.r);
    } else {
      w = wp;
      v = vp + w.cross(k.r) + xd * k.u;
    }
    const Vector3d vc = v + w.cross(l.com);
    T += 0.5 * l.mass * vc.squaredNorm() + 0.5 * w.dot(l.inertia * w);
    w_prev = w;
    v_prev = v;
  }
  return T;
}

double Dynamics::potential_energy(const ConstVectorRef& q) {
  update_transforms(q);
  Matrix3d R = base_R_;
  Vector3d p = base_p_;
  double U = 0;
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    const Work& k = work_[static_cast<std::size_t>(i)];
    p += R * k.p;
    R = R * k.R;
    U -= l.mass * gravity_world_.dot(p + R * l.com);
  }
  return U;
}

}  // namespace blockrun::robot
