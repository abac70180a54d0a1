#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Relay (in -> out), docs/diagram-format.md#48-simulinks-common-blocks, discrete with state, direct feedthrough, element by element: the
// state s switches on when u >= on_point, off when u <= off_point (on is tested first), and is
// kept in between; y_k = on_value or off_value for the state after step k's switching.
// Without a sample_time under zero crossing (docs/diagram-format.md#events) it is continuous-rate,
// its state is its mode: it watches u - on_point (rising) while off and u - off_point (falling)
// while on, element by element; the state switches at each major time (refresh_modes), and
// inside an integration the output is that of the kept state.
class Relay final : public Block {
 public:
  static BlockInfo info();
  explicit Relay(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;
  int zero_crossing_count() const override { return locating_events() ? static_cast<int>(on_.size()) : 0; }
  void zero_crossings(const Step&, double* g) const override;
  Crossing zero_crossing_direction(int e) const override { return on_[e] ? Crossing::Falling : Crossing::Rising; }
  std::string zero_crossing_name(int e) const override;
  bool refresh_modes(const Step&) override;

 private:
  // The state after switching on input x from state `on`.
  bool next(bool on, double x) const { return x >= on_point_ ? true : x <= off_point_ ? false : on; }
  double on_point_;
  double off_point_;
  double on_value_;
  double off_value_;
  bool initial_on_;
  std::vector<char> on_;
};

}  // namespace blockrun::blocks
