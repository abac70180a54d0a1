#include "blocks/math/rate_limiter.hpp"

#include <algorithm>

#include "blocks/common/limits.hpp"
#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo RateLimiter::info() {
  return BlockInfo("RateLimiter", "math",
                   "Limits the rate of change of its input, element by element: y_k = y_{k-1} + min(max(u_k - "
                   "y_{k-1}, F*T), R*T) with T the block's period, R = rising, F = falling and y_{-1} = initial. "
                   "Discrete with state (y_{k-1}), direct feedthrough.")
      .param(ParamSpec::number("rising", 1, "R, the largest rise in units per second, >= 0"))
      .param(ParamSpec::number("falling", -1, "F, the largest fall in units per second (negative), <= 0"))
      .param(ParamSpec::matrix("initial", 0, "y_{-1}, the output before the first hit: a scalar (expanded) or the "
                                             "input's size"))
      .input("in", "u, any size (direct feedthrough)")
      .output("out", "y, the input's size");
}

RateLimiter::RateLimiter(const Params& params)
    : Block(params), rising_(params.number("rising")), falling_(params.number("falling")), initial_(params.matrix("initial")) {
  if (rising_ < 0)
    throw params.error("rising", "is " + number_text(rising_) + ": the rising rate must be >= 0",
                       "a fall is limited by 'falling', which is <= 0");
  if (falling_ > 0)
    throw params.error("falling", "is " + number_text(falling_) + ": the falling rate must be <= 0",
                       "did you mean " + number_text(-falling_) + "? a fall of 2 units per second is falling: -2");
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  add_input("in");
  add_output("out");
  declare_state();
}

void RateLimiter::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (initial_.size() > 1 && Size::of(initial_) != u)
    throw sizes.input_error(0, "is " + u.str() + " but 'initial' is " + Size::of(initial_).str(),
                            "give the input the size of 'initial', or a scalar initial");
  sizes.set_output(0, u);
}

void RateLimiter::initialize() {
  const Size s = output_size(0);
  expand_into(previous_, initial_, s);
  out(0) = previous_;  // before the first hit (a sample_time with an offset) the output is y_{-1}
}

void RateLimiter::output(const Step&) {
  const double up = rising_ * period(), down = falling_ * period();
  double* y = out(0).data();
  const double* u = in(0).data();
  const double* p = previous_.data();
  const Eigen::Index n = previous_.size();
  for (Eigen::Index e = 0; e < n; ++e) y[e] = p[e] + std::min(std::max(u[e] - p[e], down), up);
}

// The state is this step's output, which phase 1 computed from the same inputs.
void RateLimiter::update(const Step&) { previous_ = out(0); }

// docs/diagram-format.md#operating-points: y_{k-1}.
int RateLimiter::discrete_state_size() const { return static_cast<int>(output_size(0).count()); }
void RateLimiter::save_state(double* to) const { std::copy_n(previous_.data(), previous_.size(), to); }
void RateLimiter::restore_state(const double* from) { std::copy_n(from, previous_.size(), previous_.data()); }

}  // namespace blockrun::blocks
