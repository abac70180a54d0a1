#include "engine/analysis/trim.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace blockrun {

namespace {

Error trim_error(const std::string& field, const std::string& message, const std::string& hint = {}) {
  Where w;
  w.field = field;
  return Error(message, w, hint);
}

// The equations as functions of the unknowns: z = [the states not fixed; the free inputs],
// R(z) = [x'; y - target].
class Equations {
 public:
  Equations(PointModel& model, const TrimRequest& request) : model_(model) {
    const int n = model.state_count();
    x_ = model.x0();
    std::vector<char> fixed(static_cast<std::size_t>(n), 0);
    for (const auto& [block, values] : request.fixed) {
      std::vector<int> elements;
      for (int i = 0; i < n; ++i)
        if (model.state_owners()[static_cast<std::size_t>(i)].first == block) elements.push_back(i);
      if (elements.empty()) {
        std::vector<std::string> owners;
        for (const auto& o : model.state_owners())
          if (owners.empty() || owners.back() != o.first) owners.push_back(o.first);
        throw trim_error("--fix", "'" + block + "' has no continuous state", did_you_mean(block, owners));
      }
      if (values.size() != 1 && values.size() != elements.size())
        throw trim_error("--fix", "'" + block + "' has " + std::to_string(elements.size()) + " states, but " +
                                      std::to_string(values.size()) + " values are given",
                         "give one value for all, or one per state");
      for (std::size_t e = 0; e < elements.size(); ++e) {
        x_(elements[e]) = values.size() == 1 ? values[0] : values[e];
        fixed[static_cast<std::size_t>(elements[e])] = 1;
      }
    }
    for (int i = 0; i < n; ++i)
      if (!fixed[static_cast<std::size_t>(i)]) free_states_.push_back(i);
    int offset = 0;
    for (std::size_t t = 0; t < request.targets.size(); ++t) {
      const SignalPoint& point = model.output_points()[t];
      int count = 0;
      for (const std::string& name : model.output_names())
        if (name.rfind(point.name + "[", 0) == 0) ++count;
      const std::vector<double>& values = request.targets[t];
      if (values.size() != 1 && static_cast<int>(values.size()) != count)
        throw trim_error("--target", "'" + point.name + "' has " + std::to_string(count) + " elements, but " +
                                         std::to_string(values.size()) + " values are given",
                         "give one value for all, or one per element");
      for (int i = 0; i < count; ++i) target_.push_back(values.size() == 1 ? values[0] : values[static_cast<std::size_t>(i)]);
      offset += count;
    }
    (void)offset;
  }

  int unknowns() const { return static_cast<int>(free_states_.size()) + model_.input_count(); }
  int equations() const { return model_.state_count() + static_cast<int>(target_.size()); }

  Eigen::VectorXd start() const {
    Eigen::VectorXd z(unknowns());
    for (std::size_t i = 0; i < free_states_.size(); ++i) z(static_cast<Eigen::Index>(i)) = x_(free_states_[i]);
    z.tail(model_.input_count()) = model_.u0();
    return z;
  }
  // The states and inputs at z.
  std::pair<Eigen::VectorXd, Eigen::VectorXd> point(const Eigen::VectorXd& z) const {
    Eigen::VectorXd x = x_;
    for (std::size_t i = 0; i < free_states_.size(); ++i) x(free_states_[i]) = z(static_cast<Eigen::Index>(i));
    return {x, z.tail(model_.input_count())};
  }
  Eigen::VectorXd residual(const Eigen::VectorXd& z) {
    const auto [x, u] = point(z);
    model_.evaluate(x, u, xdot_, y_);
    Eigen::VectorXd r(equations());
    r << xdot_, y_ - Eigen::Map<const Eigen::VectorXd>(target_.data(), static_cast<Eigen::Index>(target_.size()));
    return r;
  }
  // dR/dz by central differences (the steps of linearize).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& z) {
    Eigen::MatrixXd J(equations(), unknowns());
    const double root = std::cbrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < unknowns(); ++j) {
      const double h = root * std::max(1.0, std::abs(z(j)));
      Eigen::VectorXd plus = z, minus = z;
      plus(j) += h;
      minus(j) -= h;
      J.col(j) = (residual(plus) - residual(minus)) / (plus(j) - minus(j));
    }
    return J;
  }
  int targets() const { return static_cast<int>(target_.size()); }
  double target(int i) const { return target_[static_cast<std::size_t>(i)]; }

 private:
  PointModel& model_;
  Eigen::VectorXd x_;
  std::vector<int> free_states_;
  std::vector<double> target_;
  Eigen::VectorXd xdot_, y_;
};

double largest(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// KINSOL's callbacks: an Error thrown by an evaluation is kept and KINSOL told to stop.
struct KinsolData {
  Equations* equations;
  std::optional<Error> failure;
};

Eigen::Map<Eigen::VectorXd> view(N_Vector v) { return {N_VGetArrayPointer(v), N_VGetLength(v)}; }

int kinsol_residual(N_Vector z, N_Vector f, void* user) {
  auto* data = static_cast<KinsolData*>(user);
  try {
    view(f) = data->equations->residual(view(z));
    return 0;
  } catch (const Error& e) {
    data->failure = e;
    return -1;
  }
}

int kinsol_jacobian(N_Vector z, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  auto* data = static_cast<KinsolData*>(user);
  try {
    const Eigen::MatrixXd jac = data->equations->jacobian(view(z));
    const auto n = static_cast<Eigen::Index>(SM_ROWS_D(J));
    Eigen::Map<Eigen::MatrixXd>(SM_DATA_D(J), n, n) = jac;  // column-major, as SUNDIALS' dense matrices
    return 0;
  } catch (const Error& e) {
    data->failure = e;
    return -1;
  }
}

// Square: KINSOL's Newton with a line search, a fresh Jacobian at every iteration.
Eigen::VectorXd solve_square(Equations& equations, Eigen::VectorXd z) {
  const auto n = static_cast<sunindextype>(z.size());
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw run_error("cannot create a SUNDIALS context");
  N_Vector u = N_VNew_Serial(n, context);
  N_Vector scale = N_VNew_Serial(n, context);
  view(u) = z;
  N_VConst(1.0, scale);
  SUNMatrix J = SUNDenseMatrix(n, n, context);
  SUNLinearSolver solver = SUNLinSol_Dense(u, J, context);
  void* memory = KINCreate(context);
  KinsolData data{&equations, std::nullopt};
  KINSetErrHandlerFn(memory, [](int, const char*, const char*, char*, void*) {}, nullptr);  // trim says what remains
  KINInit(memory, kinsol_residual, u);
  KINSetUserData(memory, &data);
  KINSetLinearSolver(memory, solver, J);
  KINSetJacFn(memory, kinsol_jacobian);
  KINSetMaxSetupCalls(memory, 1);
  KINSetNumMaxIters(memory, 200);
  KINSetFuncNormTol(memory, 1e-13);
  KINSetScaledStepTol(memory, 1e-15);
  // KINSOL caps a step at 1000 |z0| (1 when z0 = 0) and gives up after five steps at the cap, so a
  // free input far from its start (a torque of 60 N m from 0) was never reached: no cap, the line
  // search alone shortens a step.
  KINSetMaxNewtonStep(memory, std::numeric_limits<double>::max());
  KINSol(memory, u, KIN_LINESEARCH, scale, scale);
  z = view(u);
  KINFree(&memory);
  SUNLinSolFree(solver);
  SUNMatDestroy(J);
  N_VDestroy(u);
  N_VDestroy(scale);
  SUNContext_Free(&context);
  if (data.failure) throw *data.failure;
  return z;
}

// More unknowns than equations: Gauss-Newton with minimum-norm steps (a complete orthogonal
// decomposition of the Jacobian), which stay nearest the start, halved while |R| does not fall.
Eigen::VectorXd solve_least_squares(Equations& equations, Eigen::VectorXd z) {
  Eigen::VectorXd r = equations.residual(z);
  for (int iteration = 0; iteration < 100 && largest(r) > 1e-13; ++iteration) {
    const Eigen::MatrixXd J = equations.jacobian(z);
    const Eigen::VectorXd step = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).solve(r);
    double alpha = 1;
    bool better = false;
    for (int halving = 0; halving < 30; ++halving, alpha /= 2) {
      const Eigen::VectorXd trial = z - alpha * step;
      const Eigen::VectorXd r_trial = equations.residual(trial);
      if (r_trial.norm() < r.norm()) {
        z = trial;
        r = r_trial;
        better = true;
        break;
      }
    }
    if (!better) break;
  }
  return z;
}

}  // namespace

TrimResult trim(PointModel& model, const TrimRequest& request) {
  if (model.discrete() && model.state_count() > 0)
    throw trim_error("trim", "the diagram's states are discrete ('" + model.state_owners()[0].first + "', every " +
                                 number_text(model.sample_time()) + " s): trim finds equilibria x' = 0 of continuous states",
                     "trim a diagram whose states are continuous; blockrun linearize takes discrete ones");
  Equations equations(model, request);
  TrimResult result;
  result.unknowns = equations.unknowns();
  result.equations = equations.equations();
  if (result.unknowns < result.equations)
    throw trim_error("trim", "more equations (" + std::to_string(result.equations) + ": " + std::to_string(model.state_count()) +
                                 " x' = 0 and " + std::to_string(equations.targets()) + " targets) than unknowns (" +
                                 std::to_string(result.unknowns) + ": " + std::to_string(result.unknowns - model.input_count()) +
                                 " states not fixed and " + std::to_string(model.input_count()) + " free inputs)",
                     "free more inputs (--free BLOCK.PORT), fix fewer states, or drop a target");
  Eigen::VectorXd z = equations.start();
  if (result.unknowns > 0) {
    if (result.unknowns == result.equations) {
      result.method = "Newton (KINSOL, line search)";
      z = solve_square(equations, z);
    } else {
      result.method = "least squares nearest the start (minimum-norm Gauss-Newton)";
      z = solve_least_squares(equations, z);
    }
  }
  const Eigen::VectorXd r = equations.residual(z);
  const int n = model.state_count();
  std::tie(result.x, result.u) = equations.point(z);
  result.largest_derivative = largest(r.head(n));
  result.largest_target_error = largest(r.tail(equations.targets()));
  for (int i = 0; i < n; ++i)
    if (std::abs(r(i)) > kTrimTolerance)
      result.remaining.push_back("x' of " + model.state_names()[static_cast<std::size_t>(i)] + " = " + number_text(r(i)));
  for (int i = 0; i < equations.targets(); ++i)
    if (!(std::abs(r(n + i)) <= kTrimTolerance))
      result.remaining.push_back(model.output_names()[static_cast<std::size_t>(i)] + " = " +
                                 number_text(r(n + i) + equations.target(i)) + ", not " + number_text(equations.target(i)));
  result.converged = result.largest_derivative <= kTrimTolerance && result.largest_target_error <= kTrimTolerance;
  return result;
}

Json operating_point_json(const PointModel& model, const TrimResult& result) {
  Json op;
  op["blockrun_op"] = 1;
  op["t"] = model.t();
  Json states = Json::object();
  for (std::size_t i = 0; i < model.state_owners().size(); ++i)
    states[model.state_owners()[i].first].push_back(result.x(static_cast<Eigen::Index>(i)));
  op["states"] = states;
  Json inputs = Json::object();
  Eigen::Index at = 0;
  for (std::size_t j = 0; j < model.input_points().size(); ++j) {
    const std::string& name = model.input_points()[j].name;
    Json values = Json::array();
    for (const std::string& element : model.input_names())
      if (element.rfind(name + "[", 0) == 0) values.push_back(result.u(at++));
    inputs[name] = values;
  }
  for (const auto& [name, values] : model.held_inputs()) inputs[name] = values;  // from --op, held there
  op["inputs"] = inputs;
  return op;
}

}  // namespace blockrun
