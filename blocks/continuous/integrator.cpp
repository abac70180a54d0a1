#include "blocks/continuous/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "blocks/common/elementwise.hpp"
#include "blocks/common/limits.hpp"
#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo Integrator::info() {
  return BlockInfo("Integrator", "continuous",
                   "Integrates its input in continuous time: x' = u, y = x, x(t_start) = initial, advanced by "
                   "the diagram's solver. Not direct feedthrough from `in`: it breaks algebraic loops. With "
                   "lower/upper limits x_0 must lie inside them, a component sitting on a limit with u pushing "
                   "outwards has x' = 0, and after each step of the solver the state is clamped into the limits "
                   "(under zero crossing the limits are located instead: x - upper, x - lower, and u while on a "
                   "limit). A non-scalar initial sets the output's size; a scalar one is expanded to the input's. "
                   "`reset` (rising, falling, either: an edge of the input `reset`; level: held at the initial "
                   "value while it is non-zero) sets x back to its initial value, clamped into the limits: under "
                   "zero crossing at the located time, otherwise at the grid time t_k where the input is seen to "
                   "have crossed since t_{k-1}, before the output is used. `initial_source: \"external\"` takes "
                   "the initial value from the input x0, read at t_start and at every reset. `out` is direct "
                   "feedthrough from `reset` and `x0` (after a reset it is the new x0). `state_port: true` adds "
                   "an output `state`, the state before any reset at the same instant, which depends on no input: "
                   "a loop from it back into x0 is no algebraic loop (the bouncing ball).")
      .param(ParamSpec::matrix("initial", 0, "the initial state x_0; its size sets the output's (a scalar is "
                                             "expanded to the input's size); not with initial_source external"))
      .param(Limits::lower_spec("the state"))
      .param(Limits::upper_spec("the state"))
      .param(ParamSpec::choice("reset", {"none", "rising", "falling", "either", "level"}, "none",
                               "none, or what of the input `reset` sets the state back to its initial value: a "
                               "rising, falling or either edge, or (level) any time it is non-zero"))
      .param(ParamSpec::choice("initial_source", {"internal", "external"}, "internal",
                               "internal: the initial state is `initial`; external: it is the input x0, read at "
                               "t_start and at every reset"))
      .param(ParamSpec::boolean("state_port", false,
                                "true adds an output `state`: the state before any reset at the same instant"))
      .input("in", "u = x': the rate, the output's size (not direct feedthrough)")
      .input("reset", "with reset other than none: a scalar, or one element per state element (direct feedthrough)")
      .input("x0", "with initial_source external: the initial state, a scalar or the state's size (direct "
                   "feedthrough)")
      .output("out", "y = x: the integral")
      .output("state", "with state_port: the state before any reset at the same instant (depends on no input)");
}

Integrator::Integrator(const Params& params) : Block(params), initial_(params.matrix("initial")) {
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  const std::string& reset = params.string("reset");
  reset_ = reset == "rising"    ? Reset::Rising
           : reset == "falling" ? Reset::Falling
           : reset == "either"  ? Reset::Either
           : reset == "level"   ? Reset::Level
                                : Reset::None;
  external_ = params.string("initial_source") == "external";
  if (external_ && params.given("initial"))
    throw params.error("initial", "is given, but with \"initial_source\": \"external\" the initial state is the input x0",
                       "remove 'initial', or set \"initial_source\": \"internal\"");
  const Limits limits = Limits::read(params);
  limited_ = limits.given;
  lower_ = limits.lower;
  upper_ = limits.upper;
  common_size(params, {{"initial", &initial_}, {"lower", &lower_}, {"upper", &upper_}});
  const Size size = Size::of(initial_);
  const Eigen::MatrixXd lo = expanded(lower_, size), hi = expanded(upper_, size);
  if (limited_ && !external_ && (lower_.size() == 1 || lower_.size() == initial_.size()) &&
      (upper_.size() == 1 || upper_.size() == initial_.size()))
    for (Eigen::Index i = 0; i < initial_.size(); ++i)
      if (initial_(i) < lo(i) || initial_(i) > hi(i))
        throw params.error("initial",
                           (initial_.size() > 1 ? "element " + std::to_string(i + 1) + " " : std::string()) + "is " +
                               number_text(initial_(i)) + ", outside the limits [" + number_text(lo(i)) + ", " +
                               number_text(hi(i)) + "]",
                           "start the integrator inside its limits");
  add_input("in", /*feedthrough=*/false);
  if (reset_ != Reset::None) reset_in_ = add_input("reset");
  if (external_) x0_in_ = add_input("x0");
  add_output("out");
  declare_output_repeatable();  // the state; a major time's reset is done before it shows it
  if (params.boolean("state_port")) state_out_ = add_state_output("state");
  declare_continuous_state();
}

void Integrator::infer_sizes(SizeContext& sizes) {
  infer_state_size(sizes, initial_, {&lower_, &upper_});
  // The state's size, where infer_state_size could tell it (else: asked again with the input).
  Size size;
  if (initial_.size() > 1) size = Size::of(initial_);
  else if (lower_.size() > 1) size = Size::of(lower_);
  else if (upper_.size() > 1) size = Size::of(upper_);
  else if (sizes.input_known(0)) size = sizes.input(0);
  else return;
  if (state_out_ >= 0) sizes.set_output(state_out_, size);
  const auto check = [&](int port, const char* what, const char* hint) {
    if (port < 0 || !sizes.input_known(port)) return;
    const Size s = sizes.input(port);
    if (s.count() != 1 && s != size)
      throw sizes.input_error(port, "is " + s.str() + ", but " + what + " is a scalar or the state's size (" + size.str() + ")",
                              hint);
  };
  check(reset_in_, "the reset", "give one reset element per state element, or a scalar that resets them all");
  check(x0_in_, "x0", "give one initial value per state element, or a scalar for all of them");
  if (reset_in_ >= 0 && sizes.input_known(reset_in_)) {
    const Eigen::Index n = sizes.input(reset_in_).count();
    reset_names_.clear();
    for (Eigen::Index j = 0; j < n; ++j) reset_names_.push_back(n == 1 ? "reset" : "reset(" + std::to_string(j + 1) + ")");
  }
}

void Integrator::initialize() {
  const Size size = output_size(0);
  auto x = continuous_state();
  lo_.resize(size.count());
  hi_.resize(size.count());
  expand_into(lo_.data(), lower_, size);
  expand_into(hi_.data(), upper_, size);
  if (external_) x.setZero();  // x0 is read at t_start's output
  else expand_into(x.data(), initial_, size);
  read_x0_ = external_;
  tested_ = false;
  if (reset_in_ >= 0) last_reset_.assign(static_cast<std::size_t>(input_size(reset_in_).count()), CrossingWatch());
  held_.assign(static_cast<std::size_t>(size.count()), 0);
  modes_.assign(static_cast<std::size_t>(size.count()), Mode::Free);
  out(0).reshaped() = x;
}

double Integrator::x0_of(Eigen::Index i) const {
  const ConstSignal x0 = in(x0_in_);
  const double v = x0.data()[x0.size() == 1 ? 0 : i];
  return std::min(std::max(v, lo_(i)), hi_(i));
}

// docs/diagram-format.md#events: at t_start and at every major time (a grid time; under zero
// crossing also a located event), never inside an integration.
void Integrator::major_time(const Step& step) {
  auto x = continuous_state();
  const Eigen::Index n = x.size();
  if (read_x0_) {
    for (Eigen::Index i = 0; i < n; ++i) x(i) = x0_of(i);
    read_x0_ = false;
  }
  if (reset_ == Reset::None) return;
  const ConstSignal r = in(reset_in_);
  const Eigen::Index count = r.size();
  const Crossing direction = reset_ == Reset::Rising ? Crossing::Rising : reset_ == Reset::Falling ? Crossing::Falling : Crossing::Either;
  for (Eigen::Index j = 0; j < count; ++j) {
    const double now = r.data()[j];
    const int change = last_reset_[static_cast<std::size_t>(j)].see(now, step.at_event);
    const bool edge = tested_ && watched(direction, change);
    // Under zero crossing the engine logs the crossing of the reset function itself.
    if (edge && !locating_events())
      report_event(step, EventKind::Reset, reset_names_[static_cast<std::size_t>(j)].c_str(), direction_of(change));
    const bool reset_now = reset_ == Reset::Level ? now != 0 : edge;
    const Eigen::Index first = count == 1 ? 0 : j, last = count == 1 ? n : j + 1;
    for (Eigen::Index i = first; i < last; ++i) {
      if (reset_ == Reset::Level) held_[static_cast<std::size_t>(i)] = reset_now;
      if (!reset_now) continue;
      x(i) = external_ ? x0_of(i) : std::min(std::max(initial_(initial_.size() == 1 ? 0 : i), lo_(i)), hi_(i));
    }
  }
  tested_ = true;
}

// y = x and x' = u as element loops (blocks/common/elementwise.hpp): the state, its derivative
// and the ports are each in their own place.
void Integrator::output(const Step& step) {
  if (!step.integrating) major_time(step);
  const auto x = continuous_state();
  const Eigen::Index n = x.size();
  double* const y = out(0).data();
  for_count(n, [&](auto c) { copy_elements_of<c>(x.data(), n, y); });
}

void Integrator::state_output(int, Signal value) { value.reshaped() = continuous_state(); }

void Integrator::derivatives(const Step&) {
  auto dx = state_derivative();
  const Eigen::Index n = dx.size();
  const double* const u = in(0).data();
  for_count(n, [&](auto c) { copy_elements_of<c>(u, n, dx.data()); });
  if (reset_ == Reset::Level)
    for (Eigen::Index i = 0; i < dx.size(); ++i)
      if (held_[static_cast<std::size_t>(i)]) dx(i) = 0;
  if (!limited_) return;
  if (locating_events()) {  // the mode the last major time left (docs/diagram-format.md#events)
    for (Eigen::Index i = 0; i < dx.size(); ++i)
      if (modes_[static_cast<std::size_t>(i)] != Mode::Free) dx(i) = 0;
    return;
  }
  const auto x = continuous_state();
  for (Eigen::Index i = 0; i < dx.size(); ++i)
    if ((x(i) <= lo_(i) && dx(i) < 0) || (x(i) >= hi_(i) && dx(i) > 0)) dx(i) = 0;
}

bool Integrator::project_state() {
  if (!limited_ || locating_events()) return false;  // under zero crossing the limits are located
  auto x = continuous_state();
  bool moved = false;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double clamped = std::min(std::max(x(i), lo_(i)), hi_(i));
    moved = moved || clamped != x(i);
    x(i) = clamped;
  }
  return moved;
}

std::string Integrator::absent_port_hint(bool input, const std::string& port) const {
  if (input && port == "x0" && !external_)
    return "\"initial_source\": \"external\" gives the Integrator an input x0 (its initial state, read at t_start "
           "and at every reset)";
  if (input && port == "reset" && reset_ == Reset::None)
    return "\"reset\": \"rising\" (or falling, either, level) gives the Integrator an input reset";
  if (!input && port == "state" && state_out_ < 0)
    return "\"state_port\": true gives the Integrator an output state (its state before any reset at the same instant)";
  return {};
}

// ---- zero crossing (docs/diagram-format.md#events) -----------------------------------------

void Integrator::build_functions() const {
  functions_.clear();
  if (reset_in_ >= 0)
    for (int j = 0; j < static_cast<int>(input_size(reset_in_).count()); ++j) functions_.push_back({Function::ResetInput, j});
  if (!limited_) return;
  const Size size = output_size(0);
  const Eigen::MatrixXd lo = expanded(lower_, size), hi = expanded(upper_, size);
  for (int i = 0; i < static_cast<int>(size.count()); ++i) {
    if (std::isfinite(hi(i))) functions_.push_back({Function::Upper, i});
    if (std::isfinite(lo(i))) functions_.push_back({Function::Lower, i});
    if (std::isfinite(hi(i)) || std::isfinite(lo(i))) functions_.push_back({Function::Rate, i});
  }
}

int Integrator::zero_crossing_count() const {
  build_functions();
  return static_cast<int>(functions_.size());
}

void Integrator::zero_crossings(const Step&, double* g) const {
  const auto x = continuous_state();
  const ConstSignal u = in(0);
  for (std::size_t f = 0; f < functions_.size(); ++f) {
    const int e = functions_[f].element;
    switch (functions_[f].kind) {
      case Function::ResetInput: g[f] = in(reset_in_).data()[e]; break;
      case Function::Upper: g[f] = x(e) - hi_(e); break;
      case Function::Lower: g[f] = x(e) - lo_(e); break;
      // While free the rate is watched by nothing: a constant that never crosses.
      case Function::Rate: g[f] = modes_[static_cast<std::size_t>(e)] == Mode::Free ? 1.0 : u.data()[e]; break;
    }
  }
}

Crossing Integrator::zero_crossing_direction(int i) const {
  const Function& f = functions_[static_cast<std::size_t>(i)];
  switch (f.kind) {
    case Function::ResetInput:
      return reset_ == Reset::Rising ? Crossing::Rising : reset_ == Reset::Falling ? Crossing::Falling : Crossing::Either;
    case Function::Upper: return Crossing::Rising;
    case Function::Lower: return Crossing::Falling;
    case Function::Rate: {
      const Mode m = modes_[static_cast<std::size_t>(f.element)];
      return m == Mode::OnLower ? Crossing::Rising : m == Mode::OnUpper ? Crossing::Falling : Crossing::Either;
    }
  }
  return Crossing::Either;
}

std::string Integrator::zero_crossing_name(int i) const {
  const Function& f = functions_[static_cast<std::size_t>(i)];
  const bool one = output_size(0).count() == 1;
  const std::string x = one ? "x" : "x(" + std::to_string(f.element + 1) + ")";
  switch (f.kind) {
    case Function::ResetInput: return reset_names_[static_cast<std::size_t>(f.element)];
    case Function::Upper: return x + " - upper";
    case Function::Lower: return x + " - lower";
    case Function::Rate: return one ? "u" : "u(" + std::to_string(f.element + 1) + ")";
  }
  return {};
}

EventKind Integrator::zero_crossing_kind(int i) const {
  return functions_[static_cast<std::size_t>(i)].kind == Function::ResetInput ? EventKind::Reset : EventKind::Crossing;
}

// After every major output pass: each limited component clamped into its limits, and its mode
// set from the state and the rate (on upper when x >= upper and u > 0, on lower when x <= lower
// and u < 0, else free). A level reset's hold was set by the output itself.
bool Integrator::refresh_modes(const Step& step) {
  bool changed = false;
  // The reset input as the engine's functions see it from here on: a block before this one may
  // have moved it in its own refresh (a clamp onto a limit), and an edge is from that value.
  if (reset_in_ >= 0)
    for (std::size_t j = 0; j < last_reset_.size(); ++j) last_reset_[j].remember(in(reset_in_).data()[j], 0, step.at_event);
  if (limited_) {
    auto x = continuous_state();
    const ConstSignal u = in(0);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double clamped = std::min(std::max(x(i), lo_(i)), hi_(i));
      if (clamped != x(i)) {
        x(i) = clamped;
        changed = true;
      }
      const double rate = u.data()[i];
      const Mode mode = x(i) >= hi_(i) && rate > 0 ? Mode::OnUpper : x(i) <= lo_(i) && rate < 0 ? Mode::OnLower : Mode::Free;
      Mode& m = modes_[static_cast<std::size_t>(i)];
      changed = changed || mode != m;
      m = mode;
    }
    if (changed) out(0).reshaped() = x;
  }
  return changed;
}

}  // namespace blockrun::blocks
