#include "blocks/logic/switch.hpp"

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo Switch::info() {
  return BlockInfo("Switch", "logic",
                   "Passes in1 where the control in2 passes the criterion, else in3, element by element: "
                   "y = (u2 >= threshold) ? u1 : u3 (or u2 > threshold, or u2 ~= 0). A 1x1 input beside larger "
                   "ones is expanded; the others must have one size. A NaN control passes only `u2 ~= 0`. "
                   "Direct feedthrough on all three inputs. Under zero crossing (ode45, cvode) it watches "
                   "u2 - threshold (u2 for `u2 ~= 0`), element by element of the control, and keeps which "
                   "input passes between events.")
      .param(ParamSpec::choice("criterion", {"u2 >= threshold", "u2 > threshold", "u2 ~= 0"}, "u2 >= threshold",
                               "when in1 is passed"))
      .param(ParamSpec::number("threshold", 0, "the threshold of the first two criteria"))
      .input("in1", "passed where the control passes")
      .input("in2", "the control, 1x1 or the output's size")
      .input("in3", "passed where the control does not pass")
      .output("out", "in1 or in3, element by element");
}

Switch::Switch(const Params& params) : Block(params), threshold_(params.number("threshold")) {
  const std::string& c = params.string("criterion");
  criterion_ = c == "u2 > threshold" ? Criterion::Above : c == "u2 ~= 0" ? Criterion::NonZero : Criterion::AtLeast;
  if (criterion_ == Criterion::NonZero && params.given("threshold"))
    throw params.error("threshold", "is not used by the criterion \"u2 ~= 0\"",
                       "leave 'threshold' out, or choose \"u2 >= threshold\" or \"u2 > threshold\"");
  add_input("in1");
  add_input("in2");
  add_input("in3");
  add_output("out");
}

void Switch::infer_sizes(SizeContext& sizes) {
  const Size y = elementwise_size(sizes, "in1 and in3 have one size (a 1x1 is expanded); the control in2 is 1x1 "
                                         "or of that size");
  for (int i = 0; i < 3; ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  if (locating_events()) {
    passes_in1_.assign(sizes.input(1).count(), 1);
    zero_side_.assign(passes_in1_.size(), 0);
    control_sign_.assign(passes_in1_.size(), 0);
  }
  sizes.set_output(0, y);
}

void Switch::output(const Step& step) {
  if (step.keep_modes && locating_events()) return output_in_modes();
  double* y = out(0).data();
  const double* a = in(0).data();
  const double* c = in(1).data();
  const double* b = in(2).data();
  const int sa = stride_[0], sc = stride_[1], sb = stride_[2];
  const Eigen::Index n = output_size(0).count();
  const double h = threshold_;
  switch (criterion_) {
    case Criterion::AtLeast:
      for (Eigen::Index e = 0; e < n; ++e) y[e] = c[e * sc] >= h ? a[e * sa] : b[e * sb];
      break;
    case Criterion::Above:
      for (Eigen::Index e = 0; e < n; ++e) y[e] = c[e * sc] > h ? a[e * sa] : b[e * sb];
      break;
    case Criterion::NonZero:
      for (Eigen::Index e = 0; e < n; ++e) y[e] = c[e * sc] != 0 ? a[e * sa] : b[e * sb];
      break;
  }
}

// Inside an integration under zero crossing (docs/diagram-format.md#events): each element passes
// the input its control element's mode says.
void Switch::output_in_modes() {
  double* y = out(0).data();
  const double* a = in(0).data();
  const double* b = in(2).data();
  const int sa = stride_[0], sc = stride_[1], sb = stride_[2];
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) y[e] = passes_in1_[e * sc] ? a[e * sa] : b[e * sb];
}

// One function per control element: u2 - threshold, or u2 for `u2 ~= 0`.
void Switch::zero_crossings(const Step&, double* g) const {
  const double* c = in(1).data();
  const double h = criterion_ == Criterion::NonZero ? 0.0 : threshold_;
  for (std::size_t j = 0; j < passes_in1_.size(); ++j) g[j] = past_zero(c[j] - h, zero_side_[j]);
}

std::string Switch::zero_crossing_name(int j) const {
  const std::string u2 = element_name("u2", j, static_cast<long>(passes_in1_.size()));
  return criterion_ == Criterion::NonZero ? u2 : u2 + " - threshold";
}

bool Switch::refresh_modes(const Step& step) {
  const double* c = in(1).data();
  const double h = criterion_ == Criterion::NonZero ? 0.0 : threshold_;
  bool changed = false;
  for (std::size_t j = 0; j < passes_in1_.size(); ++j) {
    char now = passes(c[j]) ? 1 : 0;
    // At a located event a control met exactly at its threshold is crossing it: the input past
    // it passes (`u2 ~= 0` passes in1 on both sides of 0).
    const bool on_it = step.at_event && c[j] == h;
    if (on_it) now = criterion_ == Criterion::NonZero ? 1 : passes_in1_[j] ? 0 : 1;
    changed = changed || now != passes_in1_[j];
    passes_in1_[j] = now;
    zero_side_[j] = !on_it ? 0 : criterion_ == Criterion::NonZero ? -control_sign_[j] : now ? 1 : -1;
    if (c[j] != 0) control_sign_[j] = c[j] > 0 ? 1 : -1;
  }
  return changed;
}

}  // namespace blockrun::blocks
