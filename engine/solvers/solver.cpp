#include "engine/solvers/solver.hpp"

#include <algorithm>

#include "engine/solvers/fixed_step.hpp"
#include "engine/solvers/sundials.hpp"

namespace blockrun {

const std::vector<std::string>& solver_names() {
  static const std::vector<std::string> names = {"auto", "discrete", "ode1", "ode2", "ode4", "ode45", "cvode"};
  return names;
}

bool is_fixed_step(const std::string& name) { return name == "ode1" || name == "ode2" || name == "ode4"; }

std::unique_ptr<Solver> make_solver(const SolverOptions& options) {
  if (options.name == "ode1") return std::make_unique<FixedStepSolver>(FixedStepSolver::Method::Euler);
  if (options.name == "ode2") return std::make_unique<FixedStepSolver>(FixedStepSolver::Method::Heun);
  if (options.name == "ode4") return std::make_unique<FixedStepSolver>(FixedStepSolver::Method::RungeKutta4);
  if (options.name == "ode45") return std::make_unique<SundialsSolver>(SundialsSolver::Method::DormandPrince, options);
  if (options.name == "cvode") return std::make_unique<SundialsSolver>(SundialsSolver::Method::Bdf, options);
  return nullptr;  // discrete: no continuous state
}

}  // namespace blockrun
