#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Selector (in -> out), docs/diagram-format.md#42-math: `indices` [i_1, ..., i_m], 1-based whole numbers (required;
// repeats and any order allowed).
//   y = [u(i_1); u(i_2); ...; u(i_m)], an m x 1 column vector.
// On a column vector u(i) is its i-th element; on a matrix it is MATLAB's linear index, counting
// down the columns (column-major: a 4x4 pose T has its translation at 13, 14, 15). An index
// above the input's element count is refused at size time, naming the input's size.
// Direct feedthrough.
class Selector final : public Block {
 public:
  static BlockInfo info();
  explicit Selector(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  std::vector<int> indices_;  // 0-based
};

}  // namespace blockrun::blocks
