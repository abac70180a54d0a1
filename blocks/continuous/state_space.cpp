#include "blocks/continuous/state_space.hpp"

#include <memory>

namespace blockrun::blocks {

BlockInfo StateSpace::info() {
  BlockInfo info("StateSpace", "continuous",
                 "A continuous linear system: x' = A x + B u, y = C x + D u, x(t_start) = initial, advanced by the "
                 "diagram's solver. u is m x 1 and y p x 1 for B n x m and C p x n. Direct feedthrough only when D "
                 "has a non-zero element.");
  LinearSystem::add_state_space_params(info);
  info.input("u", "the input, m x 1").output("y", "the output, p x 1");
  return info;
}

StateSpace::StateSpace(const Params& params) : StateSpace(params, LinearSystem::from_state_space(params)) {}

StateSpace::StateSpace(const Params& params, LinearSystem system) : Block(params), system_(std::move(system)) {
  add_input("u", system_.feedthrough());
  add_output("y");
  declare_continuous_state();
}

void StateSpace::infer_sizes(SizeContext& sizes) {
  sizes.set_output(0, {system_.outputs(), 1});  // before the input: it may close a loop
  if (!sizes.input_known(0)) return;
  sizes.expect_input(0, {system_.inputs(), 1},
                     system_.inputs() == 1 ? "B has one column: the input is a scalar"
                                           : "B has " + std::to_string(system_.inputs()) + " columns");
}

void StateSpace::initialize() {
  continuous_state() = system_.initial;
  out(0).col(0).noalias() = system_.C * system_.initial;  // the output before the first step
}

void StateSpace::output(const Step&) {
  auto y = out(0).col(0);
  y.noalias() = system_.C * continuous_state();
  if (system_.feedthrough()) y.noalias() += system_.D * in(0).col(0);
}

void StateSpace::derivatives(const Step&) {
  auto dx = state_derivative();
  dx.noalias() = system_.A * continuous_state();
  dx.noalias() += system_.B * in(0).col(0);
}

BlockInfo TransferFunction::info() {
  BlockInfo info("TransferFunction", "continuous",
                 "A continuous SISO transfer function num(s)/den(s), coefficients in descending powers of s, "
                 "proper (the numerator's degree at most the denominator's), zero initial state; integrated as "
                 "its controllable canonical state space (MATLAB's tf2ss). Direct feedthrough only when the two "
                 "degrees are equal.");
  LinearSystem::add_transfer_function_params(info, "s");
  info.input("u", "the input, a scalar").output("y", "the output, a scalar");
  info.make = [](const Params& params) -> std::unique_ptr<Block> {
    return std::make_unique<StateSpace>(params, LinearSystem::from_transfer_function(params, "s"));
  };
  return info;
}

}  // namespace blockrun::blocks
