// Trim (docs/diagram-format.md#linearization-and-trim): an equilibrium of a diagram, continuous
// states and free input points' values such that x' = 0 and each target output equals its value.
// Square: SUNDIALS KINSOL's Newton with a line search; more unknowns than equations: the
// least-squares solution nearest the start (minimum-norm Gauss-Newton steps); fewer: refused.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/linearize.hpp"

namespace blockrun {

struct TrimRequest {
  // Per target output point (in the PointModel's output order): its values, one per element (a
  // single value for every element).
  std::vector<std::vector<double>> targets;
  // States held at given values: a block's dotted path and its values (one for every element).
  std::vector<std::pair<std::string, std::vector<double>>> fixed;
};

struct TrimResult {
  bool converged = false;        // both below 1e-9
  Eigen::VectorXd x, u;          // every continuous state, the free inputs
  double largest_derivative = 0;  // max |x'|
  double largest_target_error = 0;
  int unknowns = 0, equations = 0;
  std::string method;  // "Newton (KINSOL, line search)" or "least squares (minimum-norm Gauss-Newton)"
  // The equations still above 1e-9: "x' of plant[2] = 0.001", "y.out[1] = 2.5, not 3".
  std::vector<std::string> remaining;
};

// The tolerance both the largest |x'| and the largest target error must reach.
inline constexpr double kTrimTolerance = 1e-9;

// Starts from the model's operating point (its states, the free inputs at their du: 0, or an
// operating-point file's values) with the fixed states set; refuses a model with discrete
// states, fewer unknowns than equations, with the counts, and a fixed block that has no
// continuous state or values of the wrong size.
TrimResult trim(PointModel& model, const TrimRequest& request);

// {"blockrun_op": 1, "t": ..., "states": {"<dotted path>": [...]}, "inputs": {"B.P": [...]}}: the
// free inputs, and the inputs an operating-point file held (PointModel::held_inputs).
Json operating_point_json(const PointModel& model, const TrimResult& result);

}  // namespace blockrun
