#include "blocks/discrete/delay.hpp"

#include "blocks/common/state_size.hpp"

#include <algorithm>
#include <string>

namespace blockrun::blocks {

BlockInfo Delay::info() {
  return BlockInfo("Delay", "discrete",
                   "Delays its input by N hits of the block: y_k = u_{k-N}, and `initial` for the first N hits. Not "
                   "direct feedthrough, so it breaks algebraic loops. Length 1 is UnitDelay. A non-scalar initial "
                   "sets the output's size; a scalar one is expanded to the input's.")
      .param(ParamSpec::integer("length", 1, "N, the delay in hits, a whole number >= 1"))
      .param(ParamSpec::matrix("initial", 0, "the output for the first N hits (and before); its size sets the "
                                             "output's (a scalar is expanded to the input's size)"))
      .input("in", "u, the output's size (not direct feedthrough)")
      .output("out", "y_k = u_{k-N}");
}

Delay::Delay(const Params& params) : Block(params), length_(params.integer("length")), initial_(params.matrix("initial")) {
  if (length_ < 1)
    throw params.error("length", "is " + std::to_string(length_) + ": a Delay is at least one hit long",
                       "no delay at all is a plain link; a delay of one step is length 1 (or UnitDelay)");
  if (length_ > 100000000)
    throw params.error("length", "is " + std::to_string(length_) + ": at most 100000000 hits");
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  add_input("in", /*feedthrough=*/false);
  add_output("out");
  declare_state();
}

void Delay::infer_sizes(SizeContext& sizes) { infer_delayed_size(sizes, initial_); }

void Delay::initialize() {
  const Size s = output_size(0);
  ring_.resize(s.count(), length_);
  if (initial_.size() == 1)
    ring_.setConstant(initial_(0, 0));
  else
    ring_.colwise() = initial_.reshaped();
  head_ = 0;
  std::copy_n(ring_.col(0).data(), s.count(), out(0).data());
}

void Delay::output(const Step&) { std::copy_n(ring_.col(head_).data(), ring_.rows(), out(0).data()); }

// u_k replaces u_{k-N}, which phase 1 has just output; the oldest record is then the next one.
void Delay::update(const Step&) {
  std::copy_n(in(0).data(), ring_.rows(), ring_.col(head_).data());
  head_ = head_ + 1 == length_ ? 0 : head_ + 1;
}

// docs/diagram-format.md#operating-points: the N records, oldest (the next output) first.
int Delay::discrete_state_size() const { return static_cast<int>(output_size(0).count() * length_); }
void Delay::save_state(double* to) const {
  for (long j = 0; j < length_; ++j)
    std::copy_n(ring_.col((head_ + j) % length_).data(), ring_.rows(), to + j * ring_.rows());
}
void Delay::restore_state(const double* from) {
  std::copy_n(from, ring_.size(), ring_.data());
  head_ = 0;
}

}  // namespace blockrun::blocks
