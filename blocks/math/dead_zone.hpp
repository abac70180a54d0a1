#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DeadZone (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = 0 for start <= u <= end, u - end above, u - start below,
// element by element; start <= end. Under zero crossing (docs/diagram-format.md#events) it watches
// u - start and u - end and keeps each element's mode, below / inside / above: inside an
// integration an element gives u - start, 0 or u - end by its mode.
class DeadZone final : public Block {
 public:
  static BlockInfo info();
  explicit DeadZone(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return 2 * static_cast<int>(mode_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  enum Mode : signed char { Below = -1, Inside = 0, Above = 1 };
  Mode mode_of(double u) const { return u < start_ ? Below : u > end_ ? Above : Inside; }
  void output_in_modes();
  double start_;
  double end_;
  std::vector<Mode> mode_;  // under zero crossing: each element's, as the last major time left it
  std::vector<signed char> zero_side_;  // per function: past_zero's side (blocks/common/zero_crossings.hpp)
};

}  // namespace blockrun::blocks
