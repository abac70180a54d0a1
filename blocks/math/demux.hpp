#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Demux (in -> out1..outN), docs/diagram-format.md#42-math: splits a column vector u into consecutive pieces.
// `outputs` (default 2, as in Simulink):
//   a count N (a scalar): N outputs of n/N elements each; refused at size time unless N divides
//     the input's length n;
//   a list of widths [w_1, ..., w_N] (two or more whole numbers >= 1): out_i gets the next w_i
//     elements; the widths must add up to n.
// A one-element list [w] reads as the count w (a scalar and a 1-vector are one value, as in
// MATLAB). out_i = u(o_i + 1 .. o_i + w_i), o_i = w_1 + ... + w_{i-1}. Direct feedthrough.
class Demux final : public Block {
 public:
  static BlockInfo info();
  explicit Demux(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  bool by_count_ = true;
  std::vector<int> widths_;   // given widths, or worked out from the count at size time
  std::vector<int> offsets_;
};

}  // namespace blockrun::blocks
