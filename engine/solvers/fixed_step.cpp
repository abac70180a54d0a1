// The fixed-step explicit Runge-Kutta solvers, h = dt, exactly the format's formulas:
//   ode1 (forward Euler)  x+ = x + h k1
//   ode2 (Heun)           x+ = x + h/2 (k1 + k2),                 k2 = f(t + h, x + h k1)
//   ode4 (classic RK4)    x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4),   k2 = f(t + h/2, x + h/2 k1),
//                         k3 = f(t + h/2, x + h/2 k2),            k4 = f(t + h, x + h k3)
// with k1 = f(t, x).
#include "engine/solvers/fixed_step.hpp"

#include "engine/signal.hpp"

namespace blockrun {

void FixedStepSolver::reset(OdeSystem& system, double) {
  system_ = &system;
  const std::size_t n = static_cast<std::size_t>(system.size());
  for (auto* v : {&start_, &k1_, &k2_, &k3_, &k4_}) v->assign(n, 0.0);
  evaluations_ = 0;
}

namespace {
// The stages' combinations, on the solver's vectors and the system's state, which never overlap.
// y = x + a k
inline void add_scaled(const double* __restrict x, double a, const double* __restrict k, int n, double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] = x[i] + a * k[i];
}

// y = x + a (k1 + k2)
inline void add_scaled_sum(const double* __restrict x, double a, const double* __restrict k1, const double* __restrict k2,
                           int n, double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] = x[i] + a * (k1[i] + k2[i]);
}

// y = x + a (k1 + 2 k2 + 2 k3 + k4)
inline void add_scaled_rk4(const double* __restrict x, double a, const double* __restrict k1, const double* __restrict k2,
                           const double* __restrict k3, const double* __restrict k4, int n, double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] = x[i] + a * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}
}  // namespace

double FixedStepSolver::advance(double t, double t_next, bool) {
  const int n = system_->size();
  // The stages are evaluated in place: each trial state is written into the system's own state,
  // which the evaluation then reads without a copy, so the step starts from a copy of x_k and
  // writes x_{k+1} over the last trial state at the end.
  double* const out = system_->state();
  double* const x = start_.data();
  copy_values(out, n, x);
  const double h = t_next - t;
  double* const k1 = k1_.data();
  double* const k2 = k2_.data();
  double* const k3 = k3_.data();
  double* const k4 = k4_.data();
  auto f = [&](double tau, double* slope) {
    system_->derivatives(tau, out, slope);
    ++evaluations_;
  };
  switch (method_) {
    case Method::Euler:
      f(t, k1);
      add_scaled(x, h, k1, n, out);
      break;
    case Method::Heun:
      f(t, k1);
      add_scaled(x, h, k1, n, out);
      f(t_next, k2);
      add_scaled_sum(x, h / 2, k1, k2, n, out);
      break;
    case Method::RungeKutta4:
      f(t, k1);
      add_scaled(x, h / 2, k1, n, out);
      f(t + h / 2, k2);
      add_scaled(x, h / 2, k2, n, out);
      f(t + h / 2, k3);
      add_scaled(x, h, k3, n, out);
      f(t_next, k4);
      add_scaled_rk4(x, h / 6, k1, k2, k3, k4, n, out);
      break;
  }
  return t_next;  // a fixed-step solver locates nothing
}

}  // namespace blockrun
