// The sizes of blocks with state whose parameters may fix their output's size before their input
// is known (integrators, delays): the same rules and messages for every one of them.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <utility>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/signal.hpp"

namespace blockrun::blocks {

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

// A delay's size (UnitDelay, Delay): a non-scalar `initial` fixes it before the input is known,
// so the block can close a feedback loop; a scalar one takes the input's. An input of another
// size than a non-scalar `initial` is refused.
void infer_delayed_size(SizeContext& sizes, const Eigen::MatrixXd& initial);

}  // namespace blockrun::blocks
