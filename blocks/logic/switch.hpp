#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Switch (in1, in2, in3 -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = in1 where the control in2 passes the criterion,
// else in3, element by element; a 1x1 input beside larger ones is expanded. Criteria:
// `u2 >= threshold` (default), `u2 > threshold`, `u2 ~= 0`. Direct feedthrough on all three.
// Under zero crossing (docs/diagram-format.md#events) it watches u2 - threshold (u2 for `u2 ~= 0`),
// one function per element of the control, and keeps which input passes: inside an integration
// each element passes the input its mode says, even where the control has crossed since.
class Switch final : public Block {
 public:
  static BlockInfo info();
  explicit Switch(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return static_cast<int>(passes_in1_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  enum class Criterion { AtLeast, Above, NonZero };
  // Whether control value c passes the criterion (in1 passes).
  bool passes(double c) const {
    return criterion_ == Criterion::AtLeast ? c >= threshold_ : criterion_ == Criterion::Above ? c > threshold_ : c != 0;
  }
  void output_in_modes();
  Criterion criterion_;
  double threshold_;
  int stride_[3] = {1, 1, 1};  // 0 for an expanded 1x1 input
  std::vector<char> passes_in1_;  // under zero crossing: per control element, the mode the last major time left
  std::vector<signed char> zero_side_;  // per function: past_zero's side (blocks/common/zero_crossings.hpp)
  std::vector<signed char> control_sign_;  // `u2 ~= 0`: the sign of u2 when last not 0
};

}  // namespace blockrun::blocks
