#include "blocks/math/dead_zone.hpp"

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo DeadZone::info() {
  return BlockInfo("DeadZone", "math",
                   "A dead zone, element by element: y = 0 for start <= u <= end, y = u - end above it, y = u - "
                   "start below it (start <= end). A NaN input gives NaN. Under zero crossing (ode45, cvode) it "
                   "watches u - start and u - end element by element and keeps each element's mode, below, "
                   "inside or above, between events.")
      .param(ParamSpec::number("start", -0.5, "the lower edge of the dead zone"))
      .param(ParamSpec::number("end", 0.5, "the upper edge of the dead zone, >= start"))
      .input("in", "u, any size")
      .output("out", "y, the input's size");
}

DeadZone::DeadZone(const Params& params) : Block(params), start_(params.number("start")), end_(params.number("end")) {
  if (start_ > end_)
    throw params.error("start", "is greater than 'end' (" + number_text(start_) + " > " + number_text(end_) + ")",
                       "start and end may have been swapped");
  add_input("in");
  add_output("out");
}

void DeadZone::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (locating_events()) {
    mode_.assign(u.count(), Inside);
    zero_side_.assign(2 * mode_.size(), 0);
  }
  sizes.set_output(0, u);
}

void DeadZone::output(const Step& step) {
  if (step.keep_modes && locating_events()) return output_in_modes();
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) {
    const double x = u[e];
    y[e] = x > end_ ? x - end_ : x < start_ ? x - start_ : x == x ? 0.0 : x;
  }
}

// Inside an integration under zero crossing (docs/diagram-format.md#events): each element by the
// mode its last major time left.
void DeadZone::output_in_modes() {
  double* y = out(0).data();
  const double* u = in(0).data();
  for (std::size_t e = 0; e < mode_.size(); ++e) {
    switch (mode_[e]) {
      case Below: y[e] = u[e] - start_; break;
      case Inside: y[e] = u[e] == u[e] ? 0.0 : u[e]; break;
      case Above: y[e] = u[e] - end_; break;
    }
  }
}

// Element e's functions: g[2e] = u_e - start, g[2e + 1] = u_e - end.
void DeadZone::zero_crossings(const Step&, double* g) const {
  const double* u = in(0).data();
  for (std::size_t e = 0; e < mode_.size(); ++e) {
    g[2 * e] = past_zero(u[e] - start_, zero_side_[2 * e]);
    g[2 * e + 1] = past_zero(u[e] - end_, zero_side_[2 * e + 1]);
  }
}

std::string DeadZone::zero_crossing_name(int f) const {
  return element_name("u", f / 2, static_cast<long>(mode_.size())) + (f % 2 == 0 ? " - start" : " - end");
}

bool DeadZone::refresh_modes(const Step& step) {
  const double* u = in(0).data();
  bool changed = false;
  for (std::size_t e = 0; e < mode_.size(); ++e) {
    Mode now = mode_of(u[e]);
    // At a located event an edge met exactly is being crossed: the mode past it.
    const bool at_start = step.at_event && u[e] == start_, at_end = step.at_event && u[e] == end_;
    if (at_start) now = mode_[e] == Below ? Inside : Below;
    else if (at_end) now = mode_[e] == Above ? Inside : Above;
    changed = changed || now != mode_[e];
    mode_[e] = now;
    zero_side_[2 * e] = at_start ? (now == Below ? -1 : 1) : 0;
    zero_side_[2 * e + 1] = at_end ? (now == Above ? 1 : -1) : 0;
  }
  return changed;
}

}  // namespace blockrun::blocks
