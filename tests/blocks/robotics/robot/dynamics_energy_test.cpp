// Energy conservation: unactuated arms (tau = 0) released from rest, integrated with the forward
// dynamics for 2 s at a 0.1 ms step. T + U must stay constant up to the integrator's error.
// The drift is reported relative to the largest kinetic energy reached (the energy that actually
// moves between T and U), so it does not depend on where the potential's zero is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tests/blocks/robotics/robot/arms.hpp"
#include "blocks/robotics/robot/dynamics.hpp"

namespace blockrun::robot {
namespace {

using Eigen::VectorXd;

struct Drift {
  double relative = 0;  // max |E(t) - E(0)| / max T(t)
  double absolute = 0;  // max |E(t) - E(0)|, J
  double max_kinetic = 0;
};

enum class Integrator { RK4, SemiImplicitEuler };

Drift simulate(Dynamics& dyn, VectorXd q, Integrator integrator, double h = 1e-4,
               double duration = 2.0) {
  const int n = dyn.dof();
  VectorXd qd = VectorXd::Zero(n), zero = VectorXd::Zero(n);
  VectorXd k1q(n), k2q(n), k3q(n), k4q(n), k1v(n), k2v(n), k3v(n), k4v(n), qt(n), vt(n);
  const double E0 = dyn.total_energy(q, qd);
  Drift d;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int s = 0; s < steps; ++s) {
    if (integrator == Integrator::RK4) {
      k1q = qd;
      dyn.forward_dynamics(q, qd, zero, k1v);
      qt = q + 0.5 * h * k1q;
      vt = qd + 0.5 * h * k1v;
      k2q = vt;
      dyn.forward_dynamics(qt, vt, zero, k2v);
      qt = q + 0.5 * h * k2q;
      vt = qd + 0.5 * h * k2v;
      k3q = vt;
      dyn.forward_dynamics(qt, vt, zero, k3v);
      qt = q + h * k3q;
      vt = qd + h * k3v;
      k4q = vt;
      dyn.forward_dynamics(qt, vt, zero, k4v);
      q += (h / 6) * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += (h / 6) * (k1v + 2 * k2v + 2 * k3v + k4v);
    } else {
      dyn.forward_dynamics(q, qd, zero, k1v);
      qd += h * k1v;
      q += h * qd;
    }
    const double T = dyn.kinetic_energy(q, qd);
    const double E = T + dyn.potential_energy(q);
    d.absolute = std::max(d.absolute, std::abs(E - E0));
    d.max_kinetic = std::max(d.max_kinetic, T);
  }
  d.relative = d.absolute / d.max_kinetic;
  return d;
}

TEST(DynamicsEnergy, TwoLinkArmReleasedFromRestConservesEnergy) {
  Dynamics dyn(test::TwoLink().robot());
  const VectorXd q0 = Eigen::Vector2d(0.3, -0.4);
  const Drift rk4 = simulate(dyn, q0, Integrator::RK4);
  const Drift euler = simulate(dyn, q0, Integrator::SemiImplicitEuler);
  std::printf("two-link, 2 s at 0.1 ms: RK4 drift %.2e J (%.2e of max T = %.2f J); "
              "semi-implicit Euler %.2e J (%.2e)\n",
              rk4.absolute, rk4.relative, rk4.max_kinetic, euler.absolute, euler.relative);
  EXPECT_GT(rk4.max_kinetic, 10.0);  // it really fell
  // Measured: 1.5e-14 (rounding level; RK4's own error at this step is far below it).
  EXPECT_LT(rk4.relative, 1e-11);
  EXPECT_LT(euler.relative, 5e-3);  // first order, bounded oscillation; measured 8.7e-4
}

TEST(DynamicsEnergy, SpatialArmsReleasedFromRestConserveEnergy) {
  for (const Convention convention : {Convention::Standard, Convention::Modified}) {
    // All revolute, so nothing slides away for ever; non-diagonal inertias, rotated base.
    Dynamics dyn(test::random_arm(5, 31, convention, /*prismatic=*/false));
    std::mt19937 rng(32);
    const VectorXd q0 = test::random_vector(5, rng, M_PI);
    const Drift rk4 = simulate(dyn, q0, Integrator::RK4);
    const Drift euler = simulate(dyn, q0, Integrator::SemiImplicitEuler);
    std::printf("5-dof %s arm, 2 s at 0.1 ms: RK4 drift %.2e J (%.2e of max T = %.2f J); "
                "semi-implicit Euler %.2e J (%.2e)\n",
                convention == Convention::Standard ? "standard" : "modified", rk4.absolute,
                rk4.relative, rk4.max_kinetic, euler.absolute, euler.relative);
    EXPECT_GT(rk4.max_kinetic, 1.0);
    // Measured: about 2e-14 (RK4), 5e-4 (semi-implicit Euler).
    EXPECT_LT(rk4.relative, 1e-11);
    EXPECT_LT(euler.relative, 5e-3);
  }
}

}  // namespace
}  // namespace blockrun::robot
