// Lower / upper limits (Saturation's output, PID's output, DiscreteIntegrator's and Integrator's
// state): each a scalar or one value per element, "-inf" / "inf" for none, left out for none. One
// reading and one set of checks for every block that takes them.
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/params.hpp"

namespace blockrun::blocks {

struct Limits {
  Eigen::MatrixXd lower, upper;  // as given; -inf / inf where absent
  bool given = false;            // either was given

  // Reads `lower` and `upper` (whatever their declared kind: number, vector or matrix); refuses
  // an empty one, a lower limit of +inf, an upper limit of -inf, two non-scalar limits with
  // different element counts, and lower > upper in any element (naming it).
  static Limits read(const Params& params);
  static ParamSpec lower_spec(const std::string& what);
  static ParamSpec upper_spec(const std::string& what);
};

}  // namespace blockrun::blocks
