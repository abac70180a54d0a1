#include "engine/solvers/sundials.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "engine/error.hpp"

namespace blockrun {

struct SundialsCallback {
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* self) {
    return static_cast<SundialsSolver*>(self)->evaluate(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int roots(realtype t, N_Vector y, realtype* g, void* self) {
    return static_cast<SundialsSolver*>(self)->evaluate_roots(t, N_VGetArrayPointer(y), g);
  }

  // CVODE's dense difference-quotient Jacobian (cvLsDenseDQJac), column by column with the
  // same increments, but in the temporaries CVODE hands over: its own allocates a vector header
  // on every call, and the step loop allocates nothing.
  static int jacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector tmp1, N_Vector tmp2,
                      N_Vector tmp3) {
    auto* solver = static_cast<SundialsSolver*>(self);
    const sunindextype n = N_VGetLength(y);
    realtype h = 0;
    CVodeGetCurrentStep(solver->memory_, &h);
    CVodeGetErrWeights(solver->memory_, tmp3);
    const double uround = std::numeric_limits<double>::epsilon(), srur = std::sqrt(uround);
    const double fnorm = N_VWrmsNorm(fy, tmp3);
    const double min_inc = fnorm != 0 ? 1000 * std::abs(h) * uround * static_cast<double>(n) * fnorm : 1.0;
    const double* yd = N_VGetArrayPointer(y);
    const double* f0 = N_VGetArrayPointer(fy);
    const double* ewt = N_VGetArrayPointer(tmp3);
    double* f1 = N_VGetArrayPointer(tmp1);
    double* yt = N_VGetArrayPointer(tmp2);
    std::copy(yd, yd + n, yt);
    for (sunindextype j = 0; j < n; ++j) {
      const double inc = std::max(srur * std::abs(yd[j]), min_inc / ewt[j]);
      yt[j] = yd[j] + inc;
      if (solver->evaluate(t, yt, f1) != 0) return -1;
      double* column = SUNDenseMatrix_Column(J, j);
      for (sunindextype i = 0; i < n; ++i) column[i] = (f1[i] - f0[i]) / inc;
      yt[j] = yd[j];
    }
    return 0;
  }
};

void linear_combination(int nvec, const double* c, const double* const* x, bool x0_is_z, double* z, long n) {
  const double c0 = c[0];
  for (long j = 0; j < n; ++j) {
    double sum = x0_is_z ? (c0 == 1 ? z[j] : z[j] * c0) : c0 * x[0][j];
    for (int i = 1; i < nvec; ++i) sum += c[i] * x[i][j];
    z[j] = sum;
  }
}

namespace {
// N_VLinearCombination for ERKStep's vectors (docs/diagram-format.md#31-continuous-time):
// linear_combination where it applies, the library's own (a scale, a linear sum, an x_i that is
// z) elsewhere.
constexpr int kMaxFusedVectors = 16;
int fused_linear_combination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  if (nvec < 3 || nvec > kMaxFusedVectors) return N_VLinearCombination_Serial(nvec, c, X, z);
  double* const zd = NV_DATA_S(z);
  const double* x[kMaxFusedVectors];
  for (int i = 0; i < nvec; ++i) {
    x[i] = NV_DATA_S(X[i]);
    if (i > 0 && x[i] == zd) return N_VLinearCombination_Serial(nvec, c, X, z);
  }
  linear_combination(nvec, c, x, X[0] == z, zd, NV_LENGTH_S(z));
  return 0;
}

// A source whose derivative jumps at a grid time (a CubicTrajectory's acceleration at t1) makes
// the first step after it fail its error test until the step is as small as the jump demands:
// from dt down to 1e-10 takes more than the libraries' default of 7 failures in a row.
constexpr int kMaxErrorTestFailures = 40;
SUNContext ctx(void* p) { return static_cast<SUNContext>(p); }
N_Vector vec(void* p) { return static_cast<N_Vector>(p); }
}  // namespace

SundialsSolver::SundialsSolver(Method method, const SolverOptions& options) : method_(method), options_(options) {}

SundialsSolver::~SundialsSolver() { release(); }

void SundialsSolver::release() {
  if (memory_) {
    if (method_ == Method::Bdf) CVodeFree(&memory_);
    else ERKStepFree(&memory_);
  }
  if (linear_) SUNLinSolFree(static_cast<SUNLinearSolver>(linear_));
  if (matrix_) SUNMatDestroy(static_cast<SUNMatrix>(matrix_));
  if (y_) N_VDestroy(vec(y_));
  if (context_) {
    SUNContext c = ctx(context_);
    SUNContext_Free(&c);
  }
  memory_ = linear_ = matrix_ = y_ = context_ = nullptr;
}

int SundialsSolver::evaluate(double t, const double* y, double* ydot) noexcept {
  try {
    system_->derivatives(t, y, ydot);
    ++evaluations_;
    return 0;
  } catch (...) {
    failure_ = std::current_exception();
    return -1;  // unrecoverable: the solver returns, and advance rethrows
  }
}

int SundialsSolver::evaluate_roots(double t, const double* y, double* g) noexcept {
  try {
    system_->roots(t, y, g);
    return 0;
  } catch (...) {
    failure_ = std::current_exception();
    return -1;
  }
}

void SundialsSolver::check(int flag, const char* call, double t) const {
  if (flag >= 0) return;
  throw Error(std::string("the solver ") + options_.name + " failed in " + call + " (flag " + std::to_string(flag) +
                  ") at t = " + number_text(t),
              {}, {}, Error::Kind::RunFailed);
}

void SundialsSolver::reset(OdeSystem& system, double t0) {
  release();
  system_ = &system;
  evaluations_ = 0;
  roots_ = system.root_count();
  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0) throw Error("cannot create a SUNDIALS context");
  context_ = c;
  N_Vector y = N_VMake_Serial(system.size(), system.state(), c);  // the engine's arena, not a copy
  y_ = y;
  // ode45: the fused linear combination of the stages (one pass over the elements instead of a
  // scale and a linear sum per stage), which ERKStep's clones of y inherit. It makes the same
  // operations on each element in the same order as the unfused scale and sums (z = c0 x0, then
  // z += c_i x_i), except for two vectors with c1 = +-c0 != 1, which ERKStep never asks for (its
  // two-vector combination is y + h a10 F0): the same numbers. Of three or more vectors, it is
  // linear_combination's, the library's operations element by element.
  if (method_ == Method::DormandPrince) {
    check(N_VEnableLinearCombination_Serial(y, SUNTRUE), "N_VEnableLinearCombination_Serial", t0);
    y->ops->nvlinearcombination = &fused_linear_combination;
  }
  const double max_step = options_.max_step;
  if (method_ == Method::Bdf) {
    memory_ = CVodeCreate(CV_BDF, c);
    check(CVodeInit(memory_, &SundialsCallback::rhs, t0, y), "CVodeInit", t0);
    check(CVodeSStolerances(memory_, options_.rtol, options_.atol), "CVodeSStolerances", t0);
    SUNMatrix a = SUNDenseMatrix(system.size(), system.size(), c);
    matrix_ = a;
    SUNLinearSolver ls = SUNLinSol_Dense(y, a, c);
    linear_ = ls;
    check(CVodeSetLinearSolver(memory_, ls, a), "CVodeSetLinearSolver", t0);
    check(CVodeSetJacFn(memory_, &SundialsCallback::jacobian), "CVodeSetJacFn", t0);
    check(CVodeSetUserData(memory_, this), "CVodeSetUserData", t0);
    if (max_step > 0) check(CVodeSetMaxStep(memory_, max_step), "CVodeSetMaxStep", t0);
    check(CVodeSetMaxNumSteps(memory_, 1000000), "CVodeSetMaxNumSteps", t0);
    check(CVodeSetMaxErrTestFails(memory_, kMaxErrorTestFailures), "CVodeSetMaxErrTestFails", t0);
    CVodeSetErrHandlerFn(memory_, [](int, const char*, const char*, char*, void*) {}, nullptr);  // we say it
    if (roots_ > 0) {
      check(CVodeRootInit(memory_, roots_, &SundialsCallback::roots), "CVodeRootInit", t0);
      CVodeSetNoInactiveRootWarn(memory_);
    }
  } else {
    memory_ = ERKStepCreate(&SundialsCallback::rhs, t0, y, c);
    check(ERKStepSetTableNum(memory_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum", t0);
    check(ERKStepSStolerances(memory_, options_.rtol, options_.atol), "ERKStepSStolerances", t0);
    check(ERKStepSetUserData(memory_, this), "ERKStepSetUserData", t0);
    if (max_step > 0) check(ERKStepSetMaxStep(memory_, max_step), "ERKStepSetMaxStep", t0);
    check(ERKStepSetMaxNumSteps(memory_, 1000000), "ERKStepSetMaxNumSteps", t0);
    check(ERKStepSetMaxErrTestFails(memory_, kMaxErrorTestFailures), "ERKStepSetMaxErrTestFails", t0);
    ERKStepSetErrHandlerFn(memory_, [](int, const char*, const char*, char*, void*) {}, nullptr);
    if (roots_ > 0) {
      check(ERKStepRootInit(memory_, roots_, &SundialsCallback::roots), "ERKStepRootInit", t0);
      ERKStepSetNoInactiveRootWarn(memory_);
    }
  }
}

double SundialsSolver::advance(double t, double t_next, bool inputs_changed) {
  N_Vector y = vec(y_);
  const double min_step = 1e-12 * std::max(1.0, std::abs(t));
  double reached = t;
  int flag = 0;
  failure_ = nullptr;
  // The directions a block watches may depend on its mode: read again at every restart.
  int* const directions = roots_ > 0 && inputs_changed ? const_cast<int*>(system_->root_directions()) : nullptr;
  if (method_ == Method::Bdf) {
    if (inputs_changed) check(CVodeReInit(memory_, t, y), "CVodeReInit", t);
    if (directions) check(CVodeSetRootDirection(memory_, directions), "CVodeSetRootDirection", t);
    check(CVodeSetStopTime(memory_, t_next), "CVodeSetStopTime", t);
    check(CVodeSetMinStep(memory_, min_step), "CVodeSetMinStep", t);
    flag = CVode(memory_, t_next, y, &reached, CV_NORMAL);
  } else {
    if (inputs_changed) check(ERKStepReset(memory_, t, y), "ERKStepReset", t);
    if (directions) check(ERKStepSetRootDirection(memory_, directions), "ERKStepSetRootDirection", t);
    check(ERKStepSetStopTime(memory_, t_next), "ERKStepSetStopTime", t);
    check(ERKStepSetMinStep(memory_, min_step), "ERKStepSetMinStep", t);
    flag = ERKStepEvolve(memory_, t_next, y, &reached, ARK_NORMAL);
  }
  if (failure_) std::rethrow_exception(failure_);
  if (flag < 0) {
    // SUNDIALS' flag names are malloc'd for the caller to free.
    char* name = method_ == Method::Bdf ? CVodeGetReturnFlagName(flag) : ERKStepGetReturnFlagName(flag);
    const std::string flag_name = name ? name : std::to_string(flag);
    std::free(name);
    const Error failure("the solver " + options_.name + " cannot meet its tolerances (rtol " + number_text(options_.rtol) +
                            ", atol " + number_text(options_.atol) + ") with a step above " + number_text(min_step) +
                            " near t = " + number_text(reached) + " (" + flag_name + ")",
                        {}, method_ == Method::Bdf ? "try cvode for a stiff system, or loosen rtol and atol"
                                                   : "try cvode if the system is stiff, or loosen rtol and atol",
                        Error::Kind::RunFailed);
    throw ToleranceFailure(failure, dominant_components());
  }
  // CV_ROOT_RETURN / ARK_ROOT_RETURN: stopped at a root, the state interpolated there.
  const bool root = method_ == Method::Bdf ? flag == CV_ROOT_RETURN : flag == ARK_ROOT_RETURN;
  return root ? reached : t_next;
}

// The components whose weighted local error |e_i| w_i, the terms of the error test's norm, is
// largest at the last step tried: those within a tenth of the largest, at most three, largest
// first (none when the solver has no estimate).
std::vector<int> SundialsSolver::dominant_components() const {
  N_Vector error = N_VClone(vec(y_));
  N_Vector weight = N_VClone(vec(y_));
  if (!error || !weight) {
    if (error) N_VDestroy(error);
    if (weight) N_VDestroy(weight);
    return {};
  }
  const bool got = method_ == Method::Bdf
                       ? CVodeGetEstLocalErrors(memory_, error) == 0 && CVodeGetErrWeights(memory_, weight) == 0
                       : ERKStepGetEstLocalErrors(memory_, error) == 0 && ERKStepGetErrWeights(memory_, weight) == 0;
  std::vector<std::pair<double, int>> terms;
  if (got) {
    const double* e = N_VGetArrayPointer(error);
    const double* w = N_VGetArrayPointer(weight);
    const int n = static_cast<int>(N_VGetLength(error));
    for (int i = 0; i < n; ++i) {
      const double term = std::abs(e[i] * w[i]);
      terms.emplace_back(std::isnan(term) ? std::numeric_limits<double>::infinity() : term, i);
    }
  }
  N_VDestroy(error);
  N_VDestroy(weight);
  std::stable_sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> dominant;
  for (const auto& [term, i] : terms) {
    if (!(term > 0) || term < terms.front().first / 10 || dominant.size() == 3) break;
    dominant.push_back(i);
  }
  return dominant;
}

}  // namespace blockrun
