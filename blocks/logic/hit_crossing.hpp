#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// HitCrossing (in -> out), docs/diagram-format.md#events, element by element: y = 1 at the
// instant u crosses `offset` in `direction` (rising, falling or either: Block's `crossed`), else 0.
// Without zero crossing it compares u at its previous hit with u now, so y = 1 at the hit whose
// interval holds the crossing (the block reports the event itself). Under zero crossing, without
// a sample_time, u - offset is a zero-crossing function the engine locates: y = 1 in the pass at
// the located t* and at the grid time after it, 0 in the solver's steps between.
class HitCrossing final : public Block {
 public:
  static BlockInfo info();
  explicit HitCrossing(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

  int zero_crossing_count() const override { return static_cast<int>(watch_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  Crossing zero_crossing_direction(int) const override { return direction_; }
  std::string zero_crossing_name(int i) const override { return names_[static_cast<std::size_t>(i)]; }
  bool refresh_modes(const Step& step) override;

 private:
  double offset_;
  Crossing direction_;
  // u - offset at the last hit (or major time, when locating); nothing to compare with at the first
  std::vector<CrossingWatch> watch_;
  std::vector<char> pending_;       // located since the last grid time: y = 1 there too
  std::vector<std::string> names_;  // "u - offset", "u(2) - offset": DIR/events.csv's detail
};

}  // namespace blockrun::blocks
