#include "blocks/discrete/transport_delay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo TransportDelay::info() {
  return BlockInfo("TransportDelay", "discrete",
                   "Delays its input by a time tau_d: y(t) = u(t - tau_d), and `initial` while t - tau_d is before "
                   "the first record (t_start at the base rate). The input is recorded at every hit and u(t - "
                   "tau_d) is the linear interpolation of the two records around t - tau_d, kept in a ring of "
                   "ceil(tau_d/T) + 2 records sized before the run (T: dt, or the block's sample_time). tau_d >= "
                   "T, so it is not direct feedthrough. A tau_d/T within 1e-9 (relative) of a whole number is "
                   "taken as that number of steps exactly. Without a sample_time under a continuous solver it is "
                   "continuous-rate: inside an integration its output at the solver's time t is the same "
                   "interpolation at t - tau_d (records are made at every grid time).")
      .param(ParamSpec::number("delay", nullptr, "tau_d in seconds, >= dt (>= the block's period)").required())
      .param(ParamSpec::matrix("initial", 0, "the output until t - tau_d reaches the first record: a scalar "
                                             "(expanded) or the input's size"))
      .input("in", "u, any size (not direct feedthrough)")
      .output("out", "u(t - tau_d), the input's size");
}

TransportDelay::TransportDelay(const Params& params)
    : Block(params), delay_(params.number("delay")), initial_(params.matrix("initial")) {
  if (!(delay_ > 0))
    throw params.error("delay", "is " + number_text(delay_) + ": a transport delay is a positive time",
                       "give tau_d in seconds, at least one step dt");
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  add_input("in", /*feedthrough=*/false);
  add_output("out");
  declare_state();
  declare_continuous_form();
}

void TransportDelay::infer_sizes(SizeContext& sizes) {
  const double T = period();
  double d = delay_ / T;
  const double whole = std::round(d);
  if (std::abs(d - whole) <= 1e-9 * whole) d = whole;
  if (d < 1)
    throw sizes.error("'delay' is " + number_text(delay_) + " s, shorter than the block's step T = " + number_text(T) +
                          " s (dt, or its sample_time)",
                      "a transport delay is at least one step: give delay >= " + number_text(T) +
                          ", or a smaller dt; a fraction of a step would need this step's input (an algebraic "
                          "loop)");
  if (d > 1e8)
    throw sizes.error("'delay' is " + number_text(delay_) + " s, " + number_text(d) +
                      " steps: at most 100000000 steps of memory");
  whole_ = static_cast<long>(std::floor(d));
  fraction_ = d - static_cast<double>(whole_);
  if (initial_.size() > 1) sizes.set_output(0, Size::of(initial_));
  const Size u = sizes.input(0);
  if (initial_.size() > 1 && u != Size::of(initial_))
    throw sizes.input_error(0, "is " + u.str() + " but 'initial' is " + Size::of(initial_).str(),
                            "give the input the size of 'initial', or a scalar initial");
  sizes.set_output(0, u);
}

void TransportDelay::initialize() {
  const Size s = output_size(0);
  expand_into(initial_full_, initial_, s);
  ring_.setZero(s.count(), whole_ + 2);
  hits_ = 0;
  out(0) = initial_full_;
}

void TransportDelay::start(RunSetup& setup) {
  t_start_ = setup.t_start;
  dt_ = setup.dt;
}

void TransportDelay::output(const Step& step) {
  if (continuous_rate()) {
    output_at(step);
    return;
  }
  const long j = hits_;
  const long capacity = whole_ + 2;
  const Eigen::Index count = ring_.rows();
  double* y = out(0).data();
  // u at hit j - n - f: before record 0 it is `initial`.
  if (static_cast<double>(j - whole_) - fraction_ < 0) {
    std::copy_n(initial_full_.data(), count, y);
    return;
  }
  const double* a = ring_.col((j - whole_) % capacity).data();
  if (fraction_ == 0) {
    std::copy_n(a, count, y);
    return;
  }
  const double* b = ring_.col((j - whole_ - 1) % capacity).data();
  const double f = fraction_;
  for (Eigen::Index e = 0; e < count; ++e) y[e] = (1 - f) * a[e] + f * b[e];
}

void TransportDelay::output_at(const Step& step) {
  const Eigen::Index count = ring_.rows();
  double* y = out(0).data();
  const double t_k = t_start_ + static_cast<double>(step.k) * dt_;  // as the simulator computes it
  // This step in the block's own clock: the run's step, less the steps before its first record
  // and those it was held through (none in a plain run, where it is step.k itself).
  const long held = std::max(0L, step.k - last_record_k_ - 1);
  const long k = step.k - k_shift_ - held;
  const double q = static_cast<double>(k - whole_) - fraction_ + (step.t - t_k) / dt_;
  if (hits_ == 0 || q < 0) {
    std::copy_n(initial_full_.data(), count, y);
    return;
  }
  const long capacity = whole_ + 2;
  const long first = std::min(static_cast<long>(std::floor(q)), hits_ - 1);  // (rounding at t_{k+1})
  const double f = q - static_cast<double>(first);
  const double* a = ring_.col(first % capacity).data();
  if (f <= 0 || first + 1 >= hits_) {
    std::copy_n(a, count, y);
    return;
  }
  const double* b = ring_.col((first + 1) % capacity).data();
  for (Eigen::Index e = 0; e < count; ++e) y[e] = (1 - f) * a[e] + f * b[e];
}

void TransportDelay::update(const Step& step) {
  if (hits_ == 0) k_shift_ = step.k;                                   // the first record
  else k_shift_ += std::max(0L, step.k - last_record_k_ - 1);         // steps it was held through
  last_record_k_ = step.k;
  std::copy_n(in(0).data(), ring_.rows(), ring_.col(hits_ % (whole_ + 2)).data());
  ++hits_;
}

// docs/diagram-format.md#operating-points: the records made so far (j), the continuous form's
// clock (k_shift, the step of the latest record), then the ring of the last n + 2 records as it
// lies (record j in column j mod (n + 2)): all the output depends on from here on.
int TransportDelay::discrete_state_size() const { return 3 + static_cast<int>(output_size(0).count() * (whole_ + 2)); }
void TransportDelay::save_state(double* to) const {
  to[0] = static_cast<double>(hits_);
  to[1] = static_cast<double>(k_shift_);
  to[2] = static_cast<double>(last_record_k_);
  std::copy_n(ring_.data(), ring_.size(), to + 3);
}
void TransportDelay::restore_state(const double* from) {
  hits_ = static_cast<long>(from[0]);
  k_shift_ = static_cast<long>(from[1]);
  last_record_k_ = static_cast<long>(from[2]);
  std::copy_n(from + 3, ring_.size(), ring_.data());
}

}  // namespace blockrun::blocks
