// Lower / upper limits of a state (DiscreteIntegrator, Integrator): each a scalar or one value
// per element, "-inf" / "inf" for none, left out for none. One reading and one set of checks
// for every block that takes them.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <utility>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/signal.hpp"

namespace blockrun::blocks {

struct Limits {
  Eigen::MatrixXd lower, upper;  // as given; -inf / inf where absent
  bool given = false;            // either was given

  // Reads `lower` and `upper`; refuses an empty one, a lower limit of +inf, an upper limit of
  // -inf, and lower > upper in any element (naming it).
  static Limits read(const Params& params);
  static ParamSpec lower_spec(const std::string& what);
  static ParamSpec upper_spec(const std::string& what);
};

// `value` as a matrix of `size`: a scalar is expanded, anything else must have that size already.
Eigen::MatrixXd expanded(const Eigen::MatrixXd& value, Size size);
// The same, written into `out` (size.count() values, column by column) or into a matrix resized
// to `size`: no allocation when it has that size already, as in a block initialised again during
// the run (an enabled subsystem's reset, engine/block.hpp).
void expand_into(double* out, const Eigen::MatrixXd& value, Size size);
void expand_into(Eigen::MatrixXd& out, const Eigen::MatrixXd& value, Size size);

// Every non-scalar among the named parameter values must have one size; returns it and the name
// that set it (nullptr when all are scalars). Refuses, at the parameter, one of another size.
std::pair<Size, const char*> common_size(const Params& params,
                                         std::initializer_list<std::pair<const char*, const Eigen::MatrixXd*>> named);

// An integrator's state size (Integrator, DiscreteIntegrator): a non-scalar `initial`, else the
// first non-scalar of `others` (gain, limits), fixes it before the input is known, so the block
// can close a feedback loop; when all are scalars it is the input's. An input of another size is
// refused, the message ending with `initial_note` or `others_note` (what set the size).
void infer_state_size(SizeContext& sizes, const Eigen::MatrixXd& initial,
                      std::initializer_list<const Eigen::MatrixXd*> others, const std::string& initial_note = "",
                      const std::string& others_note = "");

}  // namespace blockrun::blocks
