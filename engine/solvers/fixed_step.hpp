// ode1, ode2, ode4: fixed-step explicit Runge-Kutta methods (formulas in fixed_step.cpp).
#pragma once

#include <vector>

#include "engine/solvers/solver.hpp"

namespace blockrun {

class FixedStepSolver final : public Solver {
 public:
  enum class Method { Euler, Heun, RungeKutta4 };
  explicit FixedStepSolver(Method method) : method_(method) {}
  void reset(OdeSystem& system, double t0) override;
  double advance(double t, double t_stop, bool inputs_changed) override;
  long evaluations() const override { return evaluations_; }

 private:
  Method method_;
  OdeSystem* system_ = nullptr;
  std::vector<double> start_, k1_, k2_, k3_, k4_;
  long evaluations_ = 0;
};

}  // namespace blockrun
