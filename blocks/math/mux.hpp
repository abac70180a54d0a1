#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Mux (in1..inN -> out), docs/diagram-format.md#42-math: `inputs` N (a count, default 2, as in Simulink).
//   y = [u_1; u_2; ...; u_N], the column vectors stacked in order; y has n_1 + ... + n_N rows.
// Every input must be a column vector (a 1x1 counts as one); a matrix is refused.
// Direct feedthrough.
class Mux final : public Block {
 public:
  static BlockInfo info();
  explicit Mux(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  std::vector<int> offsets_;  // where each input starts in y
};

}  // namespace blockrun::blocks
