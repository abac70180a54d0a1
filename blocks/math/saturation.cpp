#include "blocks/math/saturation.hpp"

#include <cmath>
#include <string>

#include "blocks/common/limits.hpp"
#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo Saturation::info() {
  return BlockInfo("Saturation", "math",
                   "Holds its input inside [lower, upper] element by element: y = min(max(u, lower), "
                   "upper). Limits are scalars (for every element) or vectors (one per element); "
                   "\"inf\" is allowed and a limit left out is no limit. Under zero crossing (ode45, cvode) it "
                   "watches u - upper and u - lower (each finite limit, element by element) and keeps each "
                   "element's mode, below, inside or above, between events.")
      .param(ParamSpec::vector("lower", nullptr, "the lower limit, a scalar or a vector; left out: none").limit().may_be_absent())
      .param(ParamSpec::vector("upper", nullptr, "the upper limit, a scalar or a vector; left out: none").limit().may_be_absent())
      .input("in", "u")
      .output("out", "u held inside the limits");
}

Saturation::Saturation(const Params& params) : Block(params) {
  const Limits limits = Limits::read(params);  // vectors (a scalar is a 1-vector)
  lower_given_ = limits.lower.reshaped();
  upper_given_ = limits.upper.reshaped();
  add_input("in", /*feedthrough=*/true);
  add_output("out");
}

void Saturation::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  const int n = static_cast<int>(std::max(lower_given_.size(), upper_given_.size()));
  Size y = u;
  expand_input_ = false;
  if (n > 1) {
    if (u.is_scalar()) {
      y = {n, 1};
      expand_input_ = true;
    } else if (!(u == Size{n, 1})) {
      const char* which = lower_given_.size() > 1 ? "lower" : "upper";
      throw sizes.input_error(0, "is " + u.str() + " (from " + sizes.source_of(0) + ") but `" + which + "` has " +
                                     std::to_string(n) + " elements",
                              "a vector limit needs an input of the same length; a scalar limit applies to any size");
    }
  }
  lower_.resize(y.count());
  upper_.resize(y.count());
  for (int i = 0; i < y.count(); ++i) {
    lower_(i) = lower_given_(lower_given_.size() == 1 ? 0 : i);
    upper_(i) = upper_given_(upper_given_.size() == 1 ? 0 : i);
  }
  watched_.clear();
  if (locating_events()) {
    for (int i = 0; i < y.count(); ++i) {
      if (std::isfinite(upper_(i))) watched_.push_back({i, true});
      if (std::isfinite(lower_(i))) watched_.push_back({i, false});
    }
    mode_.assign(y.count(), Inside);
    zero_side_.assign(watched_.size(), 0);
  }
  sizes.set_output(0, y);
}

void Saturation::output(const Step& step) {
  if (step.keep_modes && locating_events()) return output_in_modes();
  auto y = out(0);
  const auto u = in(0);
  double* yd = y.data();
  const double* ud = u.data();
  const Eigen::Index n = y.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = ud[expand_input_ ? 0 : i];
    yd[i] = x < lower_(i) ? lower_(i) : (x > upper_(i) ? upper_(i) : x);
  }
}

// Inside an integration under zero crossing (docs/diagram-format.md#events): each element by the
// mode its last major time left.
void Saturation::output_in_modes() {
  double* y = out(0).data();
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(mode_.size()); ++i) {
    switch (mode_[i]) {
      case Below: y[i] = lower_(i); break;
      case Inside: y[i] = input(i); break;
      case Above: y[i] = upper_(i); break;
    }
  }
}

void Saturation::zero_crossings(const Step&, double* g) const {
  for (std::size_t f = 0; f < watched_.size(); ++f) {
    const int i = watched_[f].element;
    g[f] = past_zero(input(i) - (watched_[f].upper ? upper_(i) : lower_(i)), zero_side_[f]);
  }
}

// "u - upper"; "u(2) - upper" for a vector input; "u - upper(2)" for a 1x1 input beside vector limits.
std::string Saturation::zero_crossing_name(int f) const {
  const int i = watched_[f].element;
  const long n = static_cast<long>(mode_.size());
  const char* limit = watched_[f].upper ? "upper" : "lower";
  if (expand_input_) return "u - " + element_name(limit, i, n);
  return element_name("u", i, n) + " - " + limit;
}

bool Saturation::refresh_modes(const Step& step) {
  bool changed = false;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(mode_.size()); ++i) {
    const double x = input(i);
    Mode now = mode_of(x, i);
    // At a located event a limit met exactly is being crossed: the mode past it.
    if (step.at_event && x == upper_(i)) now = mode_[i] == Above ? Inside : Above;
    else if (step.at_event && x == lower_(i)) now = mode_[i] == Below ? Inside : Below;
    changed = changed || now != mode_[i];
    mode_[i] = now;
  }
  for (std::size_t f = 0; f < watched_.size(); ++f) {
    const int i = watched_[f].element;
    const bool upper = watched_[f].upper;
    const bool on_it = step.at_event && input(i) == (upper ? upper_(i) : lower_(i));
    zero_side_[f] = !on_it ? 0 : upper ? (mode_[i] == Above ? 1 : -1) : (mode_[i] == Below ? -1 : 1);
  }
  return changed;
}

}  // namespace blockrun::blocks
