// Rigid-body dynamics of serial DH chains: RNEA, CRBA, Christoffel C, forward dynamics, energy.
// The equations are in dynamics.hpp, next to each function.
#include "blocks/robotics/robot/dynamics.hpp"

#include <cmath>
#include <cstring>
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

[[noreturn, gnu::noinline]] void size_error(const char* what, Eigen::Index got, int n) {
  throw Error(std::string("dynamics: ") + what + " has " + std::to_string(got) +
                  " elements, the robot has " + std::to_string(n) + " joints",
              {}, {}, Error::Kind::RunFailed);
}

[[noreturn, gnu::noinline]] void size_error(const char* what, Eigen::Index rows, Eigen::Index cols, int n) {
  throw Error(std::string("dynamics: ") + what + " is " + std::to_string(rows) + "x" +
                  std::to_string(cols) + ", expected " + std::to_string(n) + "x" + std::to_string(n),
              {}, {}, Error::Kind::RunFailed);
}

// The tests inline, the message out of line.
inline void check_size(const char* what, Eigen::Index got, int n) {
  if (got != n) [[unlikely]] size_error(what, got, n);
}

inline void check_size(const char* what, Eigen::Index rows, Eigen::Index cols, int n) {
  if (rows != n || cols != n) [[unlikely]] size_error(what, rows, cols, n);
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

Dynamics::Dynamics(const Robot& robot, Path path)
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
  kernels_ = {&Dynamics::update_transforms, &Dynamics::rnea, &Dynamics::crba,
              &Dynamics::inertia_and_effects_general};
  if (path == Path::Fixed) {
    switch (convention_) {
      case Convention::Standard: kernels_ = kernels_for<Convention::Standard>(n_); break;
      case Convention::Modified: kernels_ = kernels_for<Convention::Modified>(n_); break;
      case Convention::Axis: kernels_ = kernels_for<Convention::Axis>(n_); break;
    }
  }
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

void Dynamics::transforms(const ConstVectorRef& q) {
  check_size("q", q.size(), n_);
  (this->*kernels_.transforms)(q.data());
}

void Dynamics::axis_joint_transform(const Link& l, double x, Work& w) {
  if (l.prismatic) {
    w.R = l.origin_R;
    w.p = l.origin_p + x * (l.origin_R * l.axis);
  } else {
    w.R.noalias() = l.origin_R * axis_rotation(l.axis, x);
    w.p = l.origin_p;
  }
  w.r.noalias() = w.R.transpose() * w.p;
  w.u = l.axis;
}

void Dynamics::update_transforms(const double* q) {
  for (int i = 0; i < n_; ++i) {
    const Link& l = links_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const double x = l.scale * q[i] + l.offset;
    // As in kinematics.cpp: the joint's variable replaces its DH field (theta for a revolute
    // joint, d for a prismatic one), which robot.hpp fixes at 0.
    if (convention_ == Convention::Axis) {
      axis_joint_transform(l, x, w);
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

void Dynamics::rnea(const double* qd, const double* qdd, bool with_gravity, double* tau) {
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

void Dynamics::crba(double* B, Eigen::Index stride) {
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
    B[i + i * stride] = k.Sw.dot(n) + k.Sv.dot(f);
    for (int j = i; j >= 1; --j) {
      const Work& c = work_[static_cast<std::size_t>(j)];
      const Work& pj = work_[static_cast<std::size_t>(j - 1)];
      f = c.R * f;
      n = c.R * n + c.p.cross(f);
      const double b = pj.Sw.dot(n) + pj.Sv.dot(f);
      B[i + (j - 1) * stride] = b;
      B[(j - 1) + i * stride] = b;
    }
  }
}

// The fixed-size code: update_transforms, rnea and crba above for N joints and convention C,
// written out on plain doubles so that the compiler keeps the per-link values in registers. Each
// operation is the one Eigen makes for the expression above, in Eigen's order (3.4, SSE2, no FMA):
// a dot product and a row of M^T v add (x0 + x1) + x2; M v and M N (M column-major) add
// (x0 + x1) + x2 in rows 0 and 1, which Eigen computes as one packet, and x0 + (x1 + x2) in row
// 2, computed alone; s * (a b^T) is (s a_i) b_j. The operations that Eigen's packets do two at a
// time stay two at a time here where that saves instructions (M v). Eigen's order is the
// general code's, whatever it is: tests/blocks/robotics/robot/dynamics_fixed_size_test.cpp
// compares the two codes bit for bit, and fails on any difference.
namespace {

struct V3 {
  double x, y, z;
};

inline V3 load(const Vector3d& v) { return {v[0], v[1], v[2]}; }
inline void store(const V3& a, Vector3d& v) { v << a.x, a.y, a.z; }
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
// Two doubles as one SSE2 register (GCC's vector extension): rows 0 and 1 of M v and M N lane by
// lane, as Eigen's packet does, each lane the scalar operations.
typedef double Pair __attribute__((vector_size(16)));
inline Pair load_pair(const double* m) {
  Pair p;
  std::memcpy(&p, m, sizeof p);
  return p;
}
// M v, M column-major (m[i + 3 j] = M(i, j)).
inline V3 mul(const double* m, const V3& v) {
  const Pair xy = (load_pair(m) * Pair{v.x, v.x} + load_pair(m + 3) * Pair{v.y, v.y}) +
                  load_pair(m + 6) * Pair{v.z, v.z};
  return {xy[0], xy[1], m[2] * v.x + (m[5] * v.y + m[8] * v.z)};
}
// M^T v.
inline V3 mul_t(const double* m, const V3& v) {
  return {(m[0] * v.x + m[1] * v.y) + m[2] * v.z, (m[3] * v.x + m[4] * v.y) + m[5] * v.z,
          (m[6] * v.x + m[7] * v.y) + m[8] * v.z};
}
// R J R^T as Eigen evaluates c.R * c.Jc * c.R.transpose(): T = R J first, then T R^T.
inline void rotate_inertia(const double* R, const double* J, double* out) {
  double T[9];
  for (int j = 0; j < 3; ++j) {
    const V3 c = mul(R, V3{J[3 * j], J[3 * j + 1], J[3 * j + 2]});
    T[3 * j] = c.x;
    T[3 * j + 1] = c.y;
    T[3 * j + 2] = c.z;
  }
  for (int j = 0; j < 3; ++j) {
    const Pair xy = (load_pair(T) * Pair{R[j], R[j]} + load_pair(T + 3) * Pair{R[j + 3], R[j + 3]}) +
                    load_pair(T + 6) * Pair{R[j + 6], R[j + 6]};
    out[3 * j] = xy[0];
    out[3 * j + 1] = xy[1];
    out[3 * j + 2] = T[2] * R[j] + (T[5] * R[j + 3] + T[8] * R[j + 6]);
  }
}

}  // namespace

template <int N, Convention C>
void Dynamics::update_transforms_fixed(const double* q) {
  const Link* links = links_.data();
  Work* work = work_.data();
  for (int i = 0; i < N; ++i) {
    const Link& l = links[i];
    Work& w = work[i];
    const double x = l.scale * q[i] + l.offset;
    if constexpr (C == Convention::Axis) {
      axis_joint_transform(l, x, w);
    } else {
      const double theta = l.prismatic ? l.theta : x;
      const double d = l.prismatic ? x : l.d;
      const double ct = std::cos(theta), st = std::sin(theta);
      const double ca = l.cos_alpha, sa = l.sin_alpha;
      double* R = w.R.data();
      V3 p;
      if constexpr (C == Convention::Standard) {
        R[0] = ct, R[3] = -st * ca, R[6] = st * sa;
        R[1] = st, R[4] = ct * ca, R[7] = -ct * sa;
        R[2] = 0, R[5] = sa, R[8] = ca;
        p = {l.a * ct, l.a * st, d};
        store({0, sa, ca}, w.u);  // z_{i-1} in frame i: R^T e_z
      } else {
        R[0] = ct, R[3] = -st, R[6] = 0;
        R[1] = st * ca, R[4] = ct * ca, R[7] = -sa;
        R[2] = st * sa, R[5] = ct * sa, R[8] = ca;
        p = {l.a, -d * sa, d * ca};
        store({0, 0, 1}, w.u);  // z_i
      }
      store(p, w.p);
      store(mul_t(R, p), w.r);
    }
  }
}

template <int N, Convention C>
void Dynamics::rnea_fixed(const double* qd, const double* qdd, bool with_gravity, double* tau) {
  constexpr bool standard = C == Convention::Standard;
  const Link* links = links_.data();
  const Work* work = work_.data();
  V3 f[N], n[N];  // wrench of link i-1 on link i, about o_i, frame i
  V3 w_prev{0, 0, 0}, wd_prev{0, 0, 0};
  V3 a_prev = with_gravity ? V3{-gravity0_[0], -gravity0_[1], -gravity0_[2]} : V3{0, 0, 0};
  for (int i = 0; i < N; ++i) {
    const Link& l = links[i];
    const Work& k = work[i];
    const double xd = qd ? l.scale * qd[i] : 0.0;
    const double xdd = qdd ? l.scale * qdd[i] : 0.0;
    const double* R = k.R.data();
    const V3 u = load(k.u), r = load(k.r);
    const V3 wp = mul_t(R, w_prev), wdp = mul_t(R, wd_prev), ap = mul_t(R, a_prev);
    V3 w, wd, a;
    if (!l.prismatic) {
      w = wp + xd * u;
      wd = (wdp + cross(wp, xd * u)) + xdd * u;
      if constexpr (standard) {
        a = (ap + cross(wd, r)) + cross(w, cross(w, r));
      } else {
        a = (ap + cross(wdp, r)) + cross(wp, cross(wp, r));
      }
    } else {
      w = wp;
      wd = wdp;
      a = (((ap + cross(wd, r)) + cross(w, cross(w, r))) + (2.0 * xd) * cross(w, u)) + xdd * u;
    }
    const V3 com = load(l.com);
    const double* I = l.inertia.data();
    const V3 ac = (a + cross(wd, com)) + cross(w, cross(w, com));
    f[i] = l.mass * ac;
    n[i] = (cross(com, f[i]) + mul(I, wd)) + cross(w, mul(I, w));
    w_prev = w;
    wd_prev = wd;
    a_prev = a;
  }
  for (int i = N - 1; i >= 0; --i) {
    const Link& l = links[i];
    const Work& k = work[i];
    if (i + 1 < N) {
      const Work& c = work[i + 1];
      const V3 fc = mul(c.R.data(), f[i + 1]);
      f[i] = f[i] + fc;
      n[i] = n[i] + (mul(c.R.data(), n[i + 1]) + cross(load(c.p), fc));
    }
    const V3 u = load(k.u);
    double t;
    if (l.prismatic) {
      t = dot(u, f[i]);
    } else if constexpr (standard) {
      t = dot(u, n[i] + cross(load(k.r), f[i]));
    } else {
      t = dot(u, n[i]);
    }
    tau[i] = l.scale * t;
  }
}

template <int N, Convention C>
void Dynamics::crba_fixed(double* B, Eigen::Index stride) {
  constexpr bool standard = C == Convention::Standard;
  const Link* links = links_.data();
  const Work* work = work_.data();
  // Composite inertia of links i..N about o_i in frame i (each link has one child, so link i's
  // own inertia plus its child's moved to frame i: the general code's += on link i's own), and
  // joint i's motion subspace.
  double M[N];
  V3 h[N], Sw[N], Sv[N];
  double J[N][9];
  const double* Jp[N];  // link N's own inertia, the others' composite in J
  M[N - 1] = links[N - 1].mass;
  h[N - 1] = load(links[N - 1].first_moment);
  Jp[N - 1] = links[N - 1].inertia_o.data();
  for (int i = 0; i < N; ++i) {
    const Link& l = links[i];
    const V3 u = load(work[i].u);
    if (l.prismatic) {
      Sw[i] = {0, 0, 0};
      Sv[i] = l.scale * u;
    } else {
      Sw[i] = l.scale * u;
      if constexpr (standard) {
        Sv[i] = cross(Sw[i], load(work[i].r));
      } else {
        Sv[i] = {0, 0, 0};
      }
    }
  }
  for (int i = N - 1; i >= 1; --i) {
    const double* R = work[i].R.data();
    const V3 p = load(work[i].p);
    const Link& parent = links[i - 1];
    const V3 hr = mul(R, h[i]);
    M[i - 1] = parent.mass + M[i];
    h[i - 1] = load(parent.first_moment) + (hr + M[i] * p);
    double Jr[9];
    rotate_inertia(R, Jp[i], Jr);
    const double hp = dot(hr, p);
    const double pv[3] = {p.x, p.y, p.z}, hv[3] = {hr.x, hr.y, hr.z};
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) {
        // Eigen folds the scalar of c.Mc * (c.p * c.p.transpose()) into the product's left side.
        Jr[row + 3 * col] -= (pv[row] * hv[col] + hv[row] * pv[col]) + (M[i] * pv[row]) * pv[col];
      }
    }
    const double diagonal = 2.0 * hp + M[i] * dot(p, p);
    Jr[0] += diagonal;
    Jr[4] += diagonal;
    Jr[8] += diagonal;
    for (int e = 0; e < 9; ++e) J[i - 1][e] = parent.inertia_o.data()[e] + Jr[e];
    Jp[i - 1] = J[i - 1];
  }
  for (int i = 0; i < N; ++i) {
    V3 n = mul(Jp[i], Sw[i]) + cross(h[i], Sv[i]);
    V3 f = M[i] * Sv[i] + cross(Sw[i], h[i]);
    B[i + i * stride] = dot(Sw[i], n) + dot(Sv[i], f);
    for (int j = i; j >= 1; --j) {
      const double* R = work[j].R.data();
      f = mul(R, f);
      n = mul(R, n) + cross(load(work[j].p), f);
      const double b = dot(Sw[j - 1], n) + dot(Sv[j - 1], f);
      B[i + (j - 1) * stride] = b;
      B[(j - 1) + i * stride] = b;
    }
  }
}

// One call for the three, inlined into one function.
template <int N, Convention C>
[[gnu::flatten]] void Dynamics::inertia_and_effects_fixed(const double* q, const double* qd, double* B, Eigen::Index stride,
                                         double* h) {
  update_transforms_fixed<N, C>(q);
  crba_fixed<N, C>(B, stride);
  rnea_fixed<N, C>(qd, nullptr, true, h);
}

template <int N, Convention C>
Dynamics::Kernels Dynamics::fixed_kernels() {
  return {&Dynamics::update_transforms_fixed<N, C>, &Dynamics::rnea_fixed<N, C>,
          &Dynamics::crba_fixed<N, C>, &Dynamics::inertia_and_effects_fixed<N, C>};
}

template <Convention C>
Dynamics::Kernels Dynamics::kernels_for(int n) {
  switch (n) {
    case 1: return fixed_kernels<1, C>();
    case 2: return fixed_kernels<2, C>();
    case 3: return fixed_kernels<3, C>();
    case 4: return fixed_kernels<4, C>();
    case 5: return fixed_kernels<5, C>();
    case 6: return fixed_kernels<6, C>();
    default: return {&Dynamics::update_transforms, &Dynamics::rnea, &Dynamics::crba,
                 &Dynamics::inertia_and_effects_general};
  }
}

void Dynamics::inverse_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                                const ConstVectorRef& qdd, VectorRef tau) {
  check_size("qd", qd.size(), n_);
  check_size("qdd", qdd.size(), n_);
  check_size("tau", tau.size(), n_);
  transforms(q);
  run_rnea(qd.data(), qdd.data(), true, tau.data());
}

void Dynamics::nonlinear_effects(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef h) {
  check_size("qd", qd.size(), n_);
  check_size("h", h.size(), n_);
  transforms(q);
  run_rnea(qd.data(), nullptr, true, h.data());
}

void Dynamics::gravity_torques(const ConstVectorRef& q, VectorRef g) {
  check_size("G", g.size(), n_);
  transforms(q);
  run_rnea(nullptr, nullptr, true, g.data());
}

void Dynamics::coriolis_torques(const ConstVectorRef& q, const ConstVectorRef& qd, VectorRef c) {
  check_size("qd", qd.size(), n_);
  check_size("C*qd", c.size(), n_);
  transforms(q);
  run_rnea(qd.data(), nullptr, false, c.data());
}

void Dynamics::inertia_matrix(const ConstVectorRef& q, MatrixRef B) {
  check_size("B", B.rows(), B.cols(), n_);
  transforms(q);
  run_crba(B.data(), B.outerStride());
}

void Dynamics::inertia_and_effects(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef B, VectorRef h) {
  check_size("B", B.rows(), B.cols(), n_);
  check_size("qd", qd.size(), n_);
  check_size("h", h.size(), n_);
  check_size("q", q.size(), n_);
  (this->*kernels_.inertia_and_effects)(q.data(), qd.data(), B.data(), B.outerStride(), h.data());
}

void Dynamics::inertia_and_effects_general(const double* q, const double* qd, double* B, Eigen::Index stride,
                                           double* h) {
  update_transforms(q);
  crba(B, stride);  // reads the transforms only; rnea neither reads nor writes what crba writes
  rnea(qd, nullptr, true, h);
}

void Dynamics::coriolis_matrix(const ConstVectorRef& q, const ConstVectorRef& qd, MatrixRef C) {
  check_size("qd", qd.size(), n_);
  check_size("C", C.rows(), C.cols(), n_);
  transforms(q);
  // c(a e_j, qd) = a c(e_j, qd): a step of qd's own size keeps the polarisation well conditioned.
  double step = n_ > 0 ? qd.cwiseAbs().maxCoeff() : 1.0;
  if (!(step > 0) || !std::isfinite(step)) step = 1.0;
  for (int j = 0; j < n_; ++j) {
    v1_ = qd;
    v1_[j] += step;
    run_rnea(v1_.data(), nullptr, false, C.col(j).data());
    v1_[j] = qd[j] - step;
    run_rnea(v1_.data(), nullptr, false, v2_.data());
    C.col(j) = (0.25 / step) * (C.col(j) - v2_);
  }
}

void Dynamics::forward_dynamics(const ConstVectorRef& q, const ConstVectorRef& qd,
                                const ConstVectorRef& tau, VectorRef qdd) {
  check_size("qd", qd.size(), n_);
  check_size("tau", tau.size(), n_);
  check_size("qdd", qdd.size(), n_);
  transforms(q);
  run_crba(B_.data(), B_.outerStride());
  run_rnea(qd.data(), nullptr, true, v1_.data());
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
  transforms(q);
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
  transforms(q);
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
