#pragma once

#include <Eigen/Core>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Lookup1D (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = f(u) element by element from `breakpoints` b_1 < ... < b_n
// (n >= 2) and `table` t_1..t_n. With b_i <= u < b_{i+1}:
//   linear:  t_i + (u - b_i)/(b_{i+1} - b_i) * (t_{i+1} - t_i)   (u = b_i gives t_i exactly)
//   nearest: t_i if u - b_i < b_{i+1} - u, else t_{i+1} (a tie takes the higher breakpoint)
//   flat:    t_i, the value at the last breakpoint <= u
// Outside [b_1, b_n]: `clip` holds t_1 / t_n; `linear` extends the end segments (linear only).
// A NaN input gives NaN. The segment is found by bisection, no allocation.
class Lookup1D final : public Block {
 public:
  static BlockInfo info();
  explicit Lookup1D(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

  enum class Interpolation { Linear, Nearest, Flat };
  // The lookup of one value, for the block and its tests.
  static double lookup(const double* b, const double* t, Eigen::Index n, double u, Interpolation interpolation,
                       bool extrapolate);

 private:
  Eigen::VectorXd breakpoints_;
  Eigen::VectorXd table_;
  Interpolation interpolation_;
  bool extrapolate_;
};

// Refuses breakpoints that are not finite and strictly increasing, or fewer than 2 (shared with
// Lookup2D).
void check_breakpoints(const Params& params, const char* name, const Eigen::VectorXd& b);
// The index i of the segment [b_i, b_{i+1}] holding u (0 <= i <= n-2), for b_1 <= u <= b_n.
Eigen::Index segment_of(const double* b, Eigen::Index n, double u);

}  // namespace blockrun::blocks
