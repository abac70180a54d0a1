// The fixed-step explicit Runge-Kutta solvers, h = dt, exactly the format's formulas:
//   ode1 (forward Euler)  x+ = x + h k1
//   ode2 (Heun)           x+ = x + h/2 (k1 + k2),                 k2 = f(t + h, x + h k1)
//   ode4 (classic RK4)    x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4),   k2 = f(t + h/2, x + h/2 k1),
//                         k3 = f(t + h/2, x + h/2 k2),            k4 = f(t + h, x + h k3)
// with k1 = f(t, x).
#include "engine/solvers/fixed_step.hpp"

#include <algorithm>

namespace blockrun {

void FixedStepSolver::reset(OdeSystem& system, double) {
  system_ = &system;
  const std::size_t n = static_cast<std::size_t>(system.size());
  for (auto* v : {&start_, &k1_, &k2_, &k3_, &k4_, &trial_}) v->assign(n, 0.0);
  evaluations_ = 0;
}

double FixedStepSolver::advance(double t, double t_next, bool) {
  const int n = system_->size();
  // The stages are evaluated at trial states that the system copies into its own state, so the
  // step starts from a copy of x_k and writes x_{k+1} back at the end.
  double* const out = system_->state();
  double* x = start_.data();
  std::copy(out, out + n, x);
  const double h = t_next - t;
  double* k1 = k1_.data();
  double* k2 = k2_.data();
  double* k3 = k3_.data();
  double* k4 = k4_.data();
  double* xi = trial_.data();
  auto f = [&](double tau, const double* state, double* slope) {
    system_->derivatives(tau, state, slope);
    ++evaluations_;
  };
  switch (method_) {
    case Method::Euler:
      f(t, x, k1);
      for (int i = 0; i < n; ++i) out[i] = x[i] + h * k1[i];
      break;
    case Method::Heun:
      f(t, x, k1);
      for (int i = 0; i < n; ++i) xi[i] = x[i] + h * k1[i];
      f(t_next, xi, k2);
      for (int i = 0; i < n; ++i) out[i] = x[i] + h / 2 * (k1[i] + k2[i]);
      break;
    case Method::RungeKutta4:
      f(t, x, k1);
      for (int i = 0; i < n; ++i) xi[i] = x[i] + h / 2 * k1[i];
      f(t + h / 2, xi, k2);
      for (int i = 0; i < n; ++i) xi[i] = x[i] + h / 2 * k2[i];
      f(t + h / 2, xi, k3);
      for (int i = 0; i < n; ++i) xi[i] = x[i] + h * k3[i];
      f(t_next, xi, k4);
      for (int i = 0; i < n; ++i) out[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      break;
  }
  return t_next;  // a fixed-step solver locates nothing
}

}  // namespace blockrun
