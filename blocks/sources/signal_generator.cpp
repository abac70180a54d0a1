#include "blocks/sources/signal_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace blockrun::blocks {

BlockInfo SignalGenerator::info() {
  return BlockInfo("SignalGenerator", "sources",
                   "A periodic waveform of frequency f in Hz: sine A sin(2 pi f t); square A sign(sin(2 pi f t)) "
                   "with +A where the sine is 0 (+A for frac(f t) <= 1/2, -A after); sawtooth A (2 frac(f t) - 1). "
                   "f t within 1e-9 (relative) of a whole number or a half counts as exactly on it, so edges on "
                   "the dt grid land there. Under zero crossing (ode45, cvode) the square's sign changes, at the "
                   "multiples of 1/(2 f), are time events: the solver stops exactly there, the output takes its new "
                   "value at that time (-A at the half periods) and holds between events "
                   "(docs/diagram-format.md#events).")
      .param(ParamSpec::choice("waveform", {"sine", "square", "sawtooth"}, "sine", "the waveform"))
      .param(ParamSpec::number("amplitude", 1, "A"))
      .param(ParamSpec::number("frequency", 1, "f in Hz (cycles per second), >= 0"))
      .output("out", "1x1");
}

SignalGenerator::SignalGenerator(const Params& params)
    : Block(params), amplitude_(params.number("amplitude")), frequency_(params.number("frequency")) {
  const std::string& w = params.string("waveform");
  waveform_ = w == "square" ? Waveform::Square : w == "sawtooth" ? Waveform::Sawtooth : Waveform::Sine;
  if (frequency_ < 0)
    throw params.error("frequency", "is " + number_text(frequency_) + ": the frequency must be >= 0 Hz",
                       "a negative frequency mirrors the wave: use a negative amplitude instead");
  add_output("out");
  if (waveform_ == Waveform::Square && frequency_ > 0) declare_time_events();  // docs/diagram-format.md#events
}

// The sign changes counted in half periods: m / (2 f), always by this expression, so that a time
// the solver stopped at is exactly t the next time and is not returned again.
double SignalGenerator::next_time_event(double t) const {
  const double half = 2 * frequency_;
  const double n = std::floor(t * half);
  for (double m = n; m <= n + 2; ++m) {
    const double edge = m / half;
    if (edge > t) {
      next_is_rising_ = std::fmod(m, 2.0) == 0;  // at whole periods -A becomes +A
      return edge;
    }
  }
  return std::numeric_limits<double>::infinity();
}

void SignalGenerator::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {1, 1}); }

double SignalGenerator::value(double t) const {
  const double ft = frequency_ * t;
  if (waveform_ == Waveform::Sine) return amplitude_ * std::sin(2 * std::numbers::pi * ft);
  // In half periods, snapped to a whole number of them.
  double h = 2 * ft;
  const double whole = std::round(h);
  if (std::abs(h - whole) <= 1e-9 * std::max(1.0, std::abs(h))) h = whole;
  const double fraction = h / 2 - std::floor(h / 2);  // frac(f t), exact for a snapped h
  // Under zero crossing the value holds from one sign change to the next, so at a half period it
  // is already the new one, -A (docs/diagram-format.md#events).
  if (waveform_ == Waveform::Square)
    return (locating_events() ? fraction < 0.5 : fraction <= 0.5) ? amplitude_ : -amplitude_;
  return amplitude_ * (2 * fraction - 1);
}

void SignalGenerator::output(const Step& step) { out(0)(0, 0) = value(step.t); }

}  // namespace blockrun::blocks
