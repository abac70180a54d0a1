#include "blocks/discrete/discrete_derivative.hpp"

#include <algorithm>

namespace blockrun::blocks {

BlockInfo DiscreteDerivative::info() {
  return BlockInfo("DiscreteDerivative", "discrete",
                   "The backward difference of its input: y_k = K (u_k - u_{k-1})/T, T the block's period and "
                   "K the `gain`. u_{-1} is `initial` when it is given (as Simulink's block, whose default 0 "
                   "makes the first output K u_0/T), else u_0, so that the first hit outputs 0. Simulink's "
                   "\"initial condition for previous weighted input K*u/Ts\" c is `initial` = c T/K here. "
                   "Direct feedthrough; its state is the previous input.")
      .param(ParamSpec::number("gain", 1, "K, the derivative's gain"))
      .param(ParamSpec::matrix("initial", nullptr,
                               "u_{-1}, the input before the first hit: a scalar for every element, or the "
                               "input's size (default: u_0, so the first output is 0)")
                 .may_be_absent())
      .input("in", "u (direct feedthrough)")
      .output("out", "y, the size of u");
}

DiscreteDerivative::DiscreteDerivative(const Params& params)
    : Block(params), gain_(params.number("gain")), has_initial_(params.given("initial")) {
  if (has_initial_) {
    initial_ = params.matrix("initial");
    if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  }
  add_input("in", /*feedthrough=*/true);
  add_output("out");
  declare_state();
}

void DiscreteDerivative::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (has_initial_ && initial_.size() > 1 && u != Size::of(initial_))
    throw sizes.input_error(0, "is " + u.str() + " but 'initial' is " + Size::of(initial_).str(),
                            "'initial' is the input before the first hit: give it the input's size, or a scalar");
  sizes.set_output(0, u);
}

void DiscreteDerivative::initialize() {
  const Size size = output_size(0);
  if (has_initial_ && initial_.size() == 1)
    previous_ = Eigen::MatrixXd::Constant(size.rows, size.cols, initial_(0, 0));
  else if (has_initial_)
    previous_ = initial_;
  else
    previous_ = Eigen::MatrixXd::Zero(size.rows, size.cols);
  first_ = !has_initial_;
  period_ = period();
  // The output before the first hit is zeros, as the engine left it.
}

void DiscreteDerivative::output(const Step&) {
  auto y = out(0);
  if (first_)
    y.setZero();
  else
    y = gain_ * (in(0) - previous_) / period_;
}

void DiscreteDerivative::update(const Step&) {
  previous_ = in(0);
  first_ = false;
}

// docs/diagram-format.md#operating-points: u_{k-1}, then 1 while no hit has been (and no `initial`).
int DiscreteDerivative::discrete_state_size() const { return static_cast<int>(output_size(0).count()) + 1; }
void DiscreteDerivative::save_state(double* to) const {
  std::copy_n(previous_.data(), previous_.size(), to);
  to[previous_.size()] = first_ ? 1.0 : 0.0;
}
void DiscreteDerivative::restore_state(const double* from) {
  std::copy_n(from, previous_.size(), previous_.data());
  first_ = from[previous_.size()] != 0;
}

}  // namespace blockrun::blocks
