#include "blocks/discrete/discrete_state_space.hpp"

#include <utility>

namespace blockrun::blocks {

BlockInfo DiscreteStateSpace::info() {
  return BlockInfo("DiscreteStateSpace", "discrete",
                   "A discrete linear system in state-space form: y_k = C x_k + D u_k, x_{k+1} = A x_k + B u_k, "
                   "counting in hits of the block, x_0 = initial. u is m x 1, y is p x 1, x has n states. A "
                   "matrix left out is zeros of the size the others imply (n from A, else B's rows, else C's "
                   "columns, else no state; m from B, else D, else 1; p from C, else D, else 1). Direct "
                   "feedthrough only when D has a non-zero element. Before its first hit y = C x_0.")
      .param(ParamSpec::matrix("A", 0, "the n x n state matrix (default zeros)").may_be_absent())
      .param(ParamSpec::matrix("B", 0, "the n x m input matrix (default zeros)").may_be_absent())
      .param(ParamSpec::matrix("C", 0, "the p x n output matrix (default zeros); a row is written [[c1, c2]]")
                 .may_be_absent())
      .param(ParamSpec::matrix("D", 0, "the p x m feedthrough matrix (default zeros)").may_be_absent())
      .param(ParamSpec::vector("initial", 0, "x_0: n numbers, or a scalar for every state"))
      .input("u", "m x 1 (direct feedthrough only when D != 0)")
      .output("y", "p x 1");
}

DiscreteStateSpace::DiscreteStateSpace(const Params& params)
    : Block(params), sys_(state_space_matrices(params)) {
  feedthrough_ = sys_.feedthrough();
  initial_ = initial_state(params, "initial", sys_.states());
  add_input("u", feedthrough_);
  add_output("y");
  declare_state();
}

void DiscreteStateSpace::infer_sizes(SizeContext& sizes) {
  sizes.set_output(0, {sys_.outputs(), 1});  // before the input's: loop-friendly
  sizes.expect_input(0, {sys_.inputs(), 1}, "u is m x 1, m = " + std::to_string(sys_.inputs()) +
                                                " the columns of B (and D)");
}

void DiscreteStateSpace::initialize() {
  x_ = initial_;
  next_.resize(x_.size());
  out(0).noalias() = sys_.C * x_;
}

void DiscreteStateSpace::output(const Step&) {
  auto y = out(0);
  y.noalias() = sys_.C * x_;
  if (feedthrough_) y.noalias() += sys_.D * in(0);
}

void DiscreteStateSpace::update(const Step&) {
  next_.noalias() = sys_.A * x_;
  next_.noalias() += sys_.B * in(0);
  std::swap(x_, next_);  // swaps the buffers, allocates nothing
}

}  // namespace blockrun::blocks
