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
void UnitDelay::output(const Step&) {
  const Eigen::Index count = x_.size();
  const double* const x = x_.data();
  double* const y = out(0).data();
  for_count(count, [&](auto n) { copy_elements_of<n>(x, count, y); });
}

void UnitDelay::update(const Step&) {
  const Eigen::Index count = x_.size();
  const double* const u = in(0).data();
  double* const x = x_.data();
  for_count(count, [&](auto n) { copy_elements_of<n>(u, count, x); });
}

// docs/diagram-format.md#operating-points: x_k.
int UnitDelay::discrete_state_size() const { return static_cast<int>(output_size(0).count()); }
void UnitDelay::save_state(double* to) const { std::copy_n(x_.data(), x_.size(), to); }
void UnitDelay::restore_state(const double* from) { std::copy_n(from, x_.size(), x_.data()); }

}  // namespace blockrun::blocks
