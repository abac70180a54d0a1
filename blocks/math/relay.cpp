#include "blocks/math/relay.hpp"

#include <algorithm>

namespace blockrun::blocks {

BlockInfo Relay::info() {
  return BlockInfo("Relay", "math",
                   "A relay with hysteresis, element by element: switches on when u >= on_point, off when u <= "
                   "off_point (on is tested first), and keeps its state in between; the output is on_value or "
                   "off_value for the state after this step's switching. Discrete with state (held between "
                   "hits), direct feedthrough. A NaN input keeps the state.")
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
}

void Relay::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void Relay::initialize() {
  on_.assign(output_size(0).count(), initial_on_);
  out(0).setConstant(initial_on_ ? on_value_ : off_value_);
}

void Relay::output(const Step&) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) y[e] = next(on_[e], u[e]) ? on_value_ : off_value_;
}

void Relay::update(const Step&) {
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

}  // namespace blockrun::blocks
