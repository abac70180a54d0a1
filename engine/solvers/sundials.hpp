// The variable-step solvers, from SUNDIALS (Debian's libsundials-dev), not from us:
//   ode45  ARKODE's explicit stepper (ERKStep) with the Dormand-Prince 5(4) table;
//   cvode  CVODE's variable-order BDF with a dense Newton solver, for stiff systems.
// The engine's continuous-state arena is wrapped as the solution vector (N_VMake_Serial: no
// copy). Each grid interval is one call with the next grid time as the stop time, so the solver
// lands on it exactly; where the held inputs changed at a grid time, the solver restarts there.
// The system's zero-crossing functions go to the libraries' own root finding (CVodeRootInit,
// ERKStepRootInit), which stops at the earliest root located to about 1e-13 relative.
#pragma once

#include <exception>
#include <memory>
#include <vector>

#include "engine/solvers/solver.hpp"

namespace blockrun {

// ode45's stage combinations z = sum c_i x_i over n elements, nvec >= 3 vectors: the operations of
// SUNDIALS' N_VLinearCombination_Serial on each element, in its order (z = c_0 x_0, or z = z c_0
// where x_0 is z, the product skipped where c_0 is 1; then z += c_i x_i for i = 1, 2, ...), so the
// same numbers, but element by element rather than vector by vector: each element stays in a
// register instead of a load and a store per vector. `x0_is_z`: x[0] is z; no other x[i] may be.
void linear_combination(int nvec, const double* c, const double* const* x, bool x0_is_z, double* z, long n);

class SundialsSolver final : public Solver {
 public:
  enum class Method { DormandPrince, Bdf };
  SundialsSolver(Method method, const SolverOptions& options);
  ~SundialsSolver() override;
  void reset(OdeSystem& system, double t0) override;
  double advance(double t, double t_stop, bool inputs_changed) override;
  long evaluations() const override { return evaluations_; }

 private:
  friend struct SundialsCallback;  // SUNDIALS' right-hand-side function calls evaluate
  int evaluate(double t, const double* y, double* ydot) noexcept;
  int evaluate_roots(double t, const double* y, double* g) noexcept;
  void release();
  void check(int flag, const char* call, double t) const;
  std::vector<int> dominant_components() const;

  Method method_;
  SolverOptions options_;
  OdeSystem* system_ = nullptr;
  // SUNDIALS' handles, kept opaque so that our installed headers need none of SUNDIALS'.
  void* context_ = nullptr;  // SUNContext
  void* y_ = nullptr;        // N_Vector over the engine's state
  void* memory_ = nullptr;   // CVODE's or ERKStep's
  void* matrix_ = nullptr;   // SUNMatrix (cvode)
  void* linear_ = nullptr;   // SUNLinearSolver (cvode)
  std::exception_ptr failure_;  // an Error thrown inside the callback, rethrown after the call
  long evaluations_ = 0;
  int roots_ = 0;  // zero-crossing functions watched (OdeSystem::root_count)
};

}  // namespace blockrun
