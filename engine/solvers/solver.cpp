#include "engine/solvers/solver.hpp"

#include "engine/error.hpp"
#include "engine/solvers/fixed_step.hpp"
#include "engine/solvers/sundials.hpp"

namespace blockrun {

namespace {
template <FixedStepSolver::Method method>
std::unique_ptr<Solver> fixed_step(const SolverOptions&) {
  return std::make_unique<FixedStepSolver>(method);
}
template <SundialsSolver::Method method>
std::unique_ptr<Solver> sundials(const SolverOptions& options) {
  return std::make_unique<SundialsSolver>(method, options);
}
}  // namespace

// docs/diagram-format.md#31-continuous-time
const std::vector<SolverKind>& solver_table() {
  using Step = SolverKind::Step;
  static const std::vector<SolverKind> table = {
      {"auto", Step::Chosen,
       "ode45 when the diagram has continuous state (or a block without sample_time that has a continuous form), otherwise discrete"},
      {"discrete", Step::None, "no continuous state allowed"},
      {"ode1", Step::Fixed, "fixed step h = dt, forward Euler", fixed_step<FixedStepSolver::Method::Euler>},
      {"ode2", Step::Fixed, "fixed step h = dt, Heun", fixed_step<FixedStepSolver::Method::Heun>},
      {"ode4", Step::Fixed, "fixed step h = dt, the classic Runge-Kutta", fixed_step<FixedStepSolver::Method::RungeKutta4>},
      {"ode45", Step::Variable, "variable step, Dormand-Prince 5(4) with error control (SUNDIALS ARKODE)",
       sundials<SundialsSolver::Method::DormandPrince>},
      {"cvode", Step::Variable, "variable step, variable order BDF for stiff systems (SUNDIALS CVODE)",
       sundials<SundialsSolver::Method::Bdf>},
  };
  return table;
}

const SolverKind* find_solver(std::string_view name) {
  for (const SolverKind& kind : solver_table())
    if (kind.name == name) return &kind;
  return nullptr;
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const SolverKind& kind : solver_table()) names.push_back(kind.name);
  return names;
}

std::string solver_names(SolverKind::Step step) {
  std::vector<std::string> names;
  for (const SolverKind& kind : solver_table())
    if (kind.step == step) names.push_back(kind.name);
  return join(names);
}

std::unique_ptr<Solver> make_solver(const SolverOptions& options) {
  const SolverKind* kind = find_solver(options.name);
  return kind && kind->make ? kind->make(options) : nullptr;  // discrete: no continuous state
}

}  // namespace blockrun
