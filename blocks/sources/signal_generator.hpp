#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// SignalGenerator (-> out), docs/diagram-format.md#48-simulinks-common-blocks, f in Hz:
//   sine:     A sin(2 pi f t)
//   square:   A sign(sin(2 pi f t)) with sign(0) = +1: +A while frac(f t) <= 1/2, else -A
//   sawtooth: A (2 frac(f t) - 1)
// frac(f t) is computed with f t snapped to a whole number or a half when within 1e-9 (relative),
// so the square's and sawtooth's edges on the dt grid land exactly there.
class SignalGenerator final : public Block {
 public:
  static BlockInfo info();
  explicit SignalGenerator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

  double value(double t) const;

 private:
  enum class Waveform { Sine, Square, Sawtooth };
  Waveform waveform_;
  double amplitude_;
  double frequency_;
};

}  // namespace blockrun::blocks
