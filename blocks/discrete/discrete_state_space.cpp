#include "blocks/discrete/discrete_state_space.hpp"

#include <algorithm>

#include <utility>

namespace blockrun::blocks {

BlockInfo DiscreteStateSpace::info() {
  BlockInfo info("DiscreteStateSpace", "discrete",
                 "A discrete linear system in state-space form: y_k = C x_k + D u_k, x_{k+1} = A x_k + B u_k, "
                 "counting in hits of the block, x_0 = initial. u is m x 1, y is p x 1, x has n states. Direct "
                 "feedthrough only when D has a non-zero element. Before its first hit y = C x_0.");
  LinearSystem::add_state_space_params(info);
  info.input("u", "m x 1 (direct feedthrough only when D != 0)").output("y", "p x 1");
  return info;
}

DiscreteStateSpace::DiscreteStateSpace(const Params& params)
    : Block(params), sys_(LinearSystem::from_state_space(params)), feedthrough_(sys_.feedthrough()) {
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
  x_ = sys_.initial;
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

// docs/diagram-format.md#operating-points: x_k.
int DiscreteStateSpace::discrete_state_size() const { return static_cast<int>(sys_.initial.size()); }
void DiscreteStateSpace::save_state(double* to) const { std::copy_n(x_.data(), x_.size(), to); }
void DiscreteStateSpace::restore_state(const double* from) { std::copy_n(from, x_.size(), x_.data()); }

}  // namespace blockrun::blocks
