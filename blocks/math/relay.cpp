#include "blocks/math/relay.hpp"


#include <algorithm>

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo Relay::info() {
  return BlockInfo("Relay", "math",
                   "A relay with hysteresis, element by element: switches on when u >= on_point, off when u <= "
                   "off_point (on is tested first), and keeps its state in between; the output is on_value or "
                   "off_value for the state after this step's switching. Discrete with state (held between "
                   "hits), direct feedthrough. A NaN input keeps the state. Without a sample_time under zero "
                   "crossing (ode45, cvode) it is continuous-rate instead: it watches u - on_point (rising) "
                   "while off and u - off_point (falling) while on, element by element (one function, named "
                   "'u - on_point/off_point' in events.csv), and switches at the located crossing.")
      .param(ParamSpec::number("on_point", 1, "switches on when u >= on_point"))
      .param(ParamSpec::number("off_point", 0, "switches off when u <= off_point; <= on_point"))
      .param(ParamSpec::number("on_value", 1, "the output while on"))
      .param(ParamSpec::number("off_value", 0, "the output while off"))
      .param(ParamSpec::choice("initial", {"off", "on"}, "off", "the state before the first hit"))
      .input("in", "u, any size (direct feedthrough)")
      .output("out", "on_value or off_value, the input's size");
}

Relay::Relay(const Params& params)
    : Block(params),
      on_point_(params.number("on_point")),
      off_point_(params.number("off_point")),
      on_value_(params.number("on_value")),
      off_value_(params.number("off_value")),
      initial_on_(params.string("initial") == "on") {
  if (on_point_ < off_point_)
    throw params.error("on_point",
                       "is less than 'off_point' (" + number_text(on_point_) + " < " + number_text(off_point_) + ")",
                       "on_point and off_point may have been swapped: the relay switches on at the higher one");
  add_input("in");
  add_output("out");
  declare_state();
  declare_state_is_mode();  // continuous-rate under zero crossing (docs/diagram-format.md#events)
}

void Relay::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  on_.assign(u.count(), initial_on_);  // the zero-crossing functions are counted before initialize
  sizes.set_output(0, u);
}

void Relay::initialize() {
  on_.assign(output_size(0).count(), initial_on_);
  out(0).setConstant(initial_on_ ? on_value_ : off_value_);
}

void Relay::output(const Step& step) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index n = output_size(0).count();
  if (step.keep_modes && locating_events()) {  // inside an integration: the kept state
    for (Eigen::Index e = 0; e < n; ++e) y[e] = on_[e] ? on_value_ : off_value_;
    return;
  }
  for (Eigen::Index e = 0; e < n; ++e) y[e] = next(on_[e], u[e]) ? on_value_ : off_value_;
}

void Relay::update(const Step&) {
  if (continuous_rate()) return;  // under zero crossing the state switches in refresh_modes
  const double* u = in(0).data();
  for (std::size_t e = 0; e < on_.size(); ++e) on_[e] = next(on_[e], u[e]);
}

// docs/diagram-format.md#operating-points: 1 for each element that is on, 0 off.
int Relay::discrete_state_size() const { return static_cast<int>(output_size(0).count()); }
void Relay::save_state(double* to) const {
  for (std::size_t e = 0; e < on_.size(); ++e) to[e] = on_[e] ? 1.0 : 0.0;
}
void Relay::restore_state(const double* from) {
  for (std::size_t e = 0; e < on_.size(); ++e) on_[e] = from[e] != 0;
}

// While off: u - on_point (watched rising); while on: u - off_point (watched falling).
void Relay::zero_crossings(const Step&, double* g) const {
  const double* u = in(0).data();
  for (std::size_t e = 0; e < on_.size(); ++e) g[e] = u[e] - (on_[e] ? off_point_ : on_point_);
}

// The name is asked once, before the run, so it names both: "u - on_point" while off (its
// crossing rising), "u - off_point" while on (falling).
std::string Relay::zero_crossing_name(int e) const {
  return element_name("u", e, static_cast<long>(on_.size())) + " - on_point/off_point";
}

bool Relay::refresh_modes(const Step&) {
  const double* u = in(0).data();
  bool changed = false;
  for (std::size_t e = 0; e < on_.size(); ++e) {
    const bool now = next(on_[e], u[e]);
    changed = changed || now != static_cast<bool>(on_[e]);
    on_[e] = now;
  }
  return changed;
}

}  // namespace blockrun::blocks
