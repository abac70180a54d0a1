#include "blocks/logic/hit_crossing.hpp"

#include <algorithm>

namespace blockrun::blocks {

BlockInfo HitCrossing::info() {
  return BlockInfo("HitCrossing", "logic",
                   "Detects u crossing `offset`, element by element: y = 1 at the instant of a crossing in "
                   "`direction`, else 0. Rising is from u < offset to u >= offset, or from u = offset to "
                   "u > offset; falling the mirror image; either is both. Without zero crossing (fixed-step "
                   "solvers, discrete, zero_crossing false, or a sample_time) it compares u at its previous "
                   "hit with u now: y = 1 at the hit whose interval holds the crossing. Under zero crossing "
                   "(ode45, cvode) u - offset is a zero-crossing function: the crossing is located at t*, and y = 1 "
                   "in the pass at t* and at the grid time after it, 0 in the solver's steps between. Each "
                   "crossing is a row of DIR/events.csv (\"u - offset rising\").")
      .param(ParamSpec::number("offset", 0, "the value u is watched crossing"))
      .param(ParamSpec::choice("direction", {"rising", "falling", "either"}, "either",
                               "which crossings count: rising, falling or either"))
      .input("in", "u, any size")
      .output("out", "1 at a crossing, else 0; the size of u");
}

HitCrossing::HitCrossing(const Params& params) : Block(params), offset_(params.number("offset")) {
  const std::string& d = params.string("direction");
  direction_ = d == "rising" ? Crossing::Rising : d == "falling" ? Crossing::Falling : Crossing::Either;
  add_input("in");
  add_output("out");
  declare_state();          // u at the previous hit
  declare_state_is_mode();  // ... and under zero crossing continuous-rate, its function located
}

void HitCrossing::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  sizes.set_output(0, u);
  const std::size_t n = static_cast<std::size_t>(u.count());
  watch_.assign(n, CrossingWatch());
  pending_.assign(n, 0);
  names_.clear();
  for (std::size_t i = 0; i < n; ++i)
    names_.push_back(n == 1 ? "u - offset" : "u(" + std::to_string(i + 1) + ") - offset");
}

void HitCrossing::initialize() {
  for (CrossingWatch& w : watch_) w.forget();
  std::fill(pending_.begin(), pending_.end(), 0);
}

void HitCrossing::zero_crossings(const Step&, double* g) const {
  const double* u = in(0).data();
  for (std::size_t i = 0; i < watch_.size(); ++i) g[i] = u[i] - offset_;
}

void HitCrossing::output(const Step& step) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const std::size_t n = watch_.size();
  if (locating_events()) {
    // docs/diagram-format.md#events: 0 inside the solver's steps; at a major time 1 where the
    // function crossed since the last one (the engine logs it), and at the grid time after an
    // event where it crossed.
    for (std::size_t i = 0; i < n; ++i) {
      const bool now = !step.keep_modes && watched(direction_, watch_[i].change(u[i] - offset_, step.at_event));
      y[i] = now || (!step.keep_modes && !step.at_event && pending_[i]) ? 1.0 : 0.0;
      if (step.keep_modes) continue;
      if (step.at_event) pending_[i] = pending_[i] || now;
      else pending_[i] = 0;
    }
    return;
  }
  // Tested at the hits: the crossing between the previous hit and this one is seen here.
  for (std::size_t i = 0; i < n; ++i) {
    const int change = watch_[i].change(u[i] - offset_, false);
    const bool hit = watched(direction_, change);
    y[i] = hit ? 1.0 : 0.0;
    if (hit) report_event(step, EventKind::Crossing, names_[i].c_str(), direction_of(change));
  }
}

void HitCrossing::update(const Step&) {
  if (locating_events()) return;  // the last value is kept by refresh_modes
  const double* u = in(0).data();
  for (std::size_t i = 0; i < watch_.size(); ++i) watch_[i].see(u[i] - offset_, false);
}

// After every major pass under zero crossing: the value the next crossing is measured from.
bool HitCrossing::refresh_modes(const Step& step) {
  const double* u = in(0).data();
  for (std::size_t i = 0; i < watch_.size(); ++i) watch_[i].see(u[i] - offset_, step.at_event);
  return false;
}

// docs/diagram-format.md#operating-points: each element's watch (u - offset at the last hit and
// how it reached 0, CrossingWatch), then the crossings located since the last grid time (1 or 0).
int HitCrossing::discrete_state_size() const {
  return (CrossingWatch::kSavedSize + 1) * static_cast<int>(watch_.size());
}
void HitCrossing::save_state(double* to) const {
  const std::size_t n = watch_.size();
  for (std::size_t i = 0; i < n; ++i) watch_[i].save(to + CrossingWatch::kSavedSize * i);
  for (std::size_t i = 0; i < n; ++i) to[CrossingWatch::kSavedSize * n + i] = pending_[i] ? 1.0 : 0.0;
}
void HitCrossing::restore_state(const double* from) {
  const std::size_t n = watch_.size();
  for (std::size_t i = 0; i < n; ++i) watch_[i].restore(from + CrossingWatch::kSavedSize * i);
  for (std::size_t i = 0; i < n; ++i) pending_[i] = from[CrossingWatch::kSavedSize * n + i] != 0;
}

}  // namespace blockrun::blocks
