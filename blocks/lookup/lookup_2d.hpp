#pragma once

#include <Eigen/Core>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Lookup2D (row, col -> out), docs/diagram-format.md#48-simulinks-common-blocks: bilinear interpolation in `table` (m x n) over
// `row_breakpoints` r (m) and `col_breakpoints` c (n), each input clipped into its breakpoints'
// range first. With r_i <= u <= r_{i+1}, c_j <= v <= c_{j+1}, a = (u - r_i)/(r_{i+1} - r_i),
// b = (v - c_j)/(c_{j+1} - c_j):
//   y = (1-a)(1-b) T_ij + a(1-b) T_{i+1,j} + (1-a) b T_{i,j+1} + a b T_{i+1,j+1}.
// Element by element, a 1x1 input expanded beside a larger one. A NaN input gives NaN.
class Lookup2D final : public Block {
 public:
  static BlockInfo info();
  explicit Lookup2D(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  Eigen::VectorXd rows_;
  Eigen::VectorXd cols_;
  Eigen::MatrixXd table_;
  int stride_[2] = {1, 1};
};

}  // namespace blockrun::blocks
