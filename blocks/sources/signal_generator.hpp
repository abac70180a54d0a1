#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// SignalGenerator (-> out), docs/diagram-format.md#48-simulinks-common-blocks, f in Hz:
//   sine:     A sin(2 pi f t)
//   square:   A sign(sin(2 pi f t)) with sign(0) = +1: +A while frac(f t) <= 1/2, else -A
//   sawtooth: A (2 frac(f t) - 1)
// frac(f t) is computed with f t snapped to a whole number or a half when within 1e-9 (relative),
// so the square's and sawtooth's edges on the dt grid land exactly there. Under zero crossing the
// square's sign changes are time events and it is -A at the half periods themselves (the value
// it holds until the next one).
class SignalGenerator final : public Block {
 public:
  static BlockInfo info();
  explicit SignalGenerator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

  // docs/diagram-format.md#events (square only): the earliest sign change after t.
  double next_time_event(double t) const override;
  const char* time_event_name() const override { return next_is_rising_ ? "rising edge" : "falling edge"; }

  double value(double t) const;

 private:
  enum class Waveform { Sine, Square, Sawtooth };
  Waveform waveform_;
  double amplitude_;
  double frequency_;
  mutable bool next_is_rising_ = true;  // what the last next_time_event found, for its name
};

}  // namespace blockrun::blocks
