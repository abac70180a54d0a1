#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// PulseGenerator (-> out), docs/diagram-format.md#48-simulinks-common-blocks, time-based from t_k: y = amplitude while t >= phase_delay and
// ((t - phase_delay) mod P) < P * pulse_width/100, else 0. The phase is counted in periods,
// c = (t - phase_delay)/P, and a c within 1e-9 (relative) of a whole number, or a fraction within
// 1e-9 of the width, is taken as exactly on that edge: edges that fall on the dt grid land there
// even when P or dt are not binary fractions (a rising edge is on, a falling edge off).
class PulseGenerator final : public Block {
 public:
  static BlockInfo info();
  explicit PulseGenerator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

  // docs/diagram-format.md#events: the earliest edge after t, and whether it rises or falls.
  double next_time_event(double t) const override;
  const char* time_event_name() const override { return next_is_rising_ ? "rising edge" : "falling edge"; }

  // The pulse at time t, for the block and its tests.
  double value(double t) const;

 private:
  double amplitude_;
  double period_s_;
  double width_;  // pulse_width / 100
  double phase_delay_;
  mutable bool next_is_rising_ = true;  // what the last next_time_event found, for its name
};

}  // namespace blockrun::blocks
