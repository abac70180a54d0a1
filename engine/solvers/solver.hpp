// Solvers for continuous state (docs/diagram-format.md#31-continuous-time). A solver sees only an OdeSystem: a vector x
// (the engine's continuous-state arena) and a function that fills x' for a time and a trial x.
// It never knows a block. Everything a solver allocates, it allocates in `reset`; `advance`
// allocates nothing.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/error.hpp"

namespace blockrun {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // The state at the solver's current time, which `advance` leaves at its end time.
  virtual double* state() = 0;
  // x' = f(t, x) into xdot (both of size()). May throw Error (a run failure).
  virtual void derivatives(double t, const double* x, double* xdot) = 0;
  // Zero-crossing functions the variable-step solvers watch while they integrate
  // (docs/diagram-format.md#events): how many, g(t, x) into g, and the sign change each watches
  // (+1 rising, -1 falling, 0 either), read again at every restart. May throw as derivatives does.
  virtual int root_count() const { return 0; }
  virtual void roots(double t, const double* x, double* g) { (void)t, (void)x, (void)g; }
  virtual const int* root_directions() const { return nullptr; }
};

struct SolverOptions {
  std::string name;   // ode1, ode2, ode4, ode45, cvode
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0;  // 0: none beyond the grid interval
};

// A variable-step solver that cannot meet its tolerances: its Error, and the state components
// whose weighted local error estimates are largest (indices into the state, largest first), for
// the engine to name the blocks that hold them.
struct ToleranceFailure : Error {
  ToleranceFailure(const Error& error, std::vector<int> dominant) : Error(error), components(std::move(dominant)) {}
  std::vector<int> components;
};

class Solver {
 public:
  virtual ~Solver() = default;
  // Before the run: the system, its size, the start time; x is already x_0.
  virtual void reset(OdeSystem& system, double t0) = 0;
  // Integrates the state from t towards t_stop (the next grid time, or a time event before it),
  // landing on t_stop exactly, and returns the time it reached: t_stop, or, for a solver that
  // locates roots of the system's zero-crossing functions, the earliest root before it (the
  // state is then the state there). `inputs_changed`: the held (discrete) inputs of the
  // continuous part, or the state itself (a reset, a clamp into limits), changed at t: a solver
  // that carries history (steps, stages) restarts there instead of carrying it across the jump.
  virtual double advance(double t, double t_stop, bool inputs_changed) = 0;
  // Work done, for the run's summary and benchmarks.
  virtual long evaluations() const = 0;
};

// Every solver a diagram may name in `simulation.solver`, in one table (solver.cpp): adding a
// solver is a row there. The loader, the compiler, --schema and --check read it.
struct SolverKind {
  enum class Step {
    Chosen,    // auto: the compiler picks `ode45` or `discrete`
    None,      // discrete: no continuous state
    Fixed,     // h = dt: rtol, atol and max_step have no use
    Variable,  // error-controlled: takes rtol, atol and max_step
  };
  std::string name;
  Step step;
  std::string doc;  // one line: "variable step, Dormand-Prince 5(4) with error control (SUNDIALS ARKODE)"
  std::unique_ptr<Solver> (*make)(const SolverOptions& options) = nullptr;  // none for auto and discrete
};
const std::vector<SolverKind>& solver_table();
const SolverKind* find_solver(std::string_view name);
// The names, in the table's order.
std::vector<std::string> solver_names();
// The names of one kind of step, for messages: "ode1, ode2, ode4".
std::string solver_names(SolverKind::Step step);
// The solver named in `options` (null for discrete).
std::unique_ptr<Solver> make_solver(const SolverOptions& options);

}  // namespace blockrun
