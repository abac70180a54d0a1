#include "blocks/sources/pulse_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace blockrun::blocks {

BlockInfo PulseGenerator::info() {
  return BlockInfo("PulseGenerator", "sources",
                   "A pulse train computed from t_k: amplitude while t >= phase_delay and ((t - phase_delay) mod "
                   "P) < P * pulse_width/100, else 0. Each edge takes the new value (a rising edge is on, a "
                   "falling edge off); a time within 1e-9 of a period (relative) counts as on its edge, so edges on "
                   "the dt grid land there exactly. Under zero crossing (ode45, cvode) each edge is a time event: the "
                   "solver stops exactly there and the output holds between events "
                   "(docs/diagram-format.md#events).")
      .param(ParamSpec::number("amplitude", 1, "the pulse's height"))
      .param(ParamSpec::number("period", 1, "P in seconds, > 0"))
      .param(ParamSpec::number("pulse_width", 50, "the pulse's width in per cent of P, in (0, 100)"))
      .param(ParamSpec::number("phase_delay", 0, "the time of the first rising edge, in seconds"))
      .output("out", "1x1");
}

PulseGenerator::PulseGenerator(const Params& params)
    : Block(params),
      amplitude_(params.number("amplitude")),
      period_s_(params.number("period")),
      width_(params.number("pulse_width") / 100),
      phase_delay_(params.number("phase_delay")) {
  if (!(period_s_ > 0))
    throw params.error("period", "is " + number_text(period_s_) + ": the period must be > 0 seconds");
  const double w = params.number("pulse_width");
  if (!(w > 0 && w < 100))
    throw params.error("pulse_width", "is " + number_text(w) + ": the width is a percentage of the period in (0, 100)",
                       w >= 100 ? "a pulse as wide as its period is a Constant (or a Step)"
                       : w > 0  ? ""
                                : "a width of 0 never pulses; e.g. 50 is half the period");
  add_output("out");
  declare_time_events();  // docs/diagram-format.md#events: each rising and falling edge
}

// The edges counted in whole periods from phase_delay: rising at phase_delay + n P, falling at
// phase_delay + (n + width) P, n = 0, 1, ... Computed by the same expressions whatever t is, so
// that an edge the solver stopped at is exactly t the next time and is not returned again.
double PulseGenerator::next_time_event(double t) const {
  const double n = std::max(0.0, std::floor((t - phase_delay_) / period_s_));
  for (double m = n; m <= n + 2; ++m) {
    const double rising = phase_delay_ + m * period_s_;
    if (rising > t) {
      next_is_rising_ = true;
      return rising;
    }
    const double falling = phase_delay_ + (m + width_) * period_s_;
    if (falling > t) {
      next_is_rising_ = false;
      return falling;
    }
  }
  return std::numeric_limits<double>::infinity();  // t too large for a period to move it
}

void PulseGenerator::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {1, 1}); }

double PulseGenerator::value(double t) const {
  double c = (t - phase_delay_) / period_s_;  // the phase, in periods
  const double whole = std::round(c);
  const double tol = 1e-9 * std::max(1.0, std::abs(c));
  if (std::abs(c - whole) <= tol) c = whole;
  if (c < 0) return 0;
  const double fraction = c - std::floor(c);
  if (std::abs(fraction - width_) <= tol) return 0;  // on the falling edge
  return fraction < width_ ? amplitude_ : 0;
}

void PulseGenerator::output(const Step& step) { out(0)(0, 0) = value(step.t); }

}  // namespace blockrun::blocks
