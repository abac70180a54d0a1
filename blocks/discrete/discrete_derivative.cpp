#include "blocks/discrete/discrete_derivative.hpp"

namespace blockrun::blocks {

BlockInfo DiscreteDerivative::info() {
  return BlockInfo("DiscreteDerivative", "discrete",
                   "The backward difference of its input: y_k = (u_k - u_{k-1})/T, T the block's period, with "
                   "u_{-1} = u_0 so the first hit outputs 0. Direct feedthrough; its state is the previous "
                   "input.")
      .input("in", "u (direct feedthrough)")
      .output("out", "y, the size of u");
}

DiscreteDerivative::DiscreteDerivative(const Params& params) : Block(params) {
  add_input("in", /*feedthrough=*/true);
  add_output("out");
  declare_state();
}

void DiscreteDerivative::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void DiscreteDerivative::initialize() {
  const Size size = output_size(0);
  previous_ = Eigen::MatrixXd::Zero(size.rows, size.cols);
  first_ = true;
  period_ = period();
  // The output before the first hit is zeros, as the engine left it.
}

void DiscreteDerivative::output(const Step&) {
  auto y = out(0);
  if (first_)
    y.setZero();
  else
    y = (in(0) - previous_) / period_;
}

void DiscreteDerivative::update(const Step&) {
  previous_ = in(0);
  first_ = false;
}

}  // namespace blockrun::blocks
