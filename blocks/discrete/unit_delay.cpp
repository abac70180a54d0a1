#include "blocks/discrete/unit_delay.hpp"

#include <algorithm>

#include "blocks/common/elementwise.hpp"
#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo UnitDelay::info() {
  return BlockInfo("UnitDelay", "discrete",
                   "Delays its input by one hit of the block: y_k = x_k, x_{k+1} = u_k, x_0 = initial. Not "
                   "direct feedthrough, so it breaks algebraic loops. A non-scalar initial sets the output's "
                   "size; a scalar one is expanded to the input's.")
      .param(ParamSpec::matrix("initial", 0, "x_0, the output at the first hit (and before); its size sets the "
                                             "output's (a scalar is expanded to the input's size)"))
      .input("in", "u, the output's size (not direct feedthrough)")
      .output("out", "y_k = u_{k-1}");
}

UnitDelay::UnitDelay(const Params& params) : Block(params), initial_(params.matrix("initial")) {
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  add_input("in", /*feedthrough=*/false);
  add_output("out");
  declare_state();
}

void UnitDelay::infer_sizes(SizeContext& sizes) { infer_delayed_size(sizes, initial_); }

void UnitDelay::initialize() {
  const Size size = output_size(0);
  if (initial_.size() == 1)
    x_ = Eigen::MatrixXd::Constant(size.rows, size.cols, initial_(0, 0));
  else
    x_ = initial_;
  out(0) = x_;
}

// The input, the output and x_ have one size (infer_delayed_size).
template <int N>
void UnitDelay::output_of(Block& block, const Step&) {
  UnitDelay& delay = static_cast<UnitDelay&>(block);
  copy_elements_of<N>(delay.x_.data(), delay.x_.size(), delay.out(0).data());
}

template <int N>
void UnitDelay::update_of(Block& block, const Step&) {
  UnitDelay& delay = static_cast<UnitDelay&>(block);
  copy_elements_of<N>(delay.in(0).data(), delay.x_.size(), delay.x_.data());
}

void UnitDelay::output(const Step& step) {
  for_count(x_.size(), [&](auto n) { output_of<n>(*this, step); });
}

void UnitDelay::update(const Step& step) {
  for_count(x_.size(), [&](auto n) { update_of<n>(*this, step); });
}

Block::StepFunction UnitDelay::output_function() const {
  return chosen_for_count(x_.size(), [](auto n) -> StepFunction { return &output_of<n>; });
}

Block::StepFunction UnitDelay::update_function() const {
  return chosen_for_count(x_.size(), [](auto n) -> StepFunction { return &update_of<n>; });
}

// docs/diagram-format.md#operating-points: x_k.
int UnitDelay::discrete_state_size() const { return static_cast<int>(output_size(0).count()); }
void UnitDelay::save_state(double* to) const { std::copy_n(x_.data(), x_.size(), to); }
void UnitDelay::restore_state(const double* from) { std::copy_n(from, x_.size(), x_.data()); }

}  // namespace blockrun::blocks
