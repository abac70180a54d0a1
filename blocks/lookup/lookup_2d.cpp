#include "blocks/lookup/lookup_2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "blocks/lookup/lookup_1d.hpp"

namespace blockrun::blocks {

BlockInfo Lookup2D::info() {
  return BlockInfo("Lookup2D", "lookup",
                   "A two-dimensional lookup table: bilinear interpolation of table (m x n) at (row, col), the "
                   "row input over row_breakpoints (m) and the col input over col_breakpoints (n), each clipped "
                   "into its breakpoints' range first (no extrapolation). A point on a breakpoint gives the "
                   "table's value exactly. Element by element; a 1x1 input beside a larger one is expanded. A "
                   "NaN input gives NaN.")
      .param(ParamSpec::vector("row_breakpoints", nullptr, "r_1 < ... < r_m, strictly increasing, m >= 2").required())
      .param(ParamSpec::vector("col_breakpoints", nullptr, "c_1 < ... < c_n, strictly increasing, n >= 2").required())
      .param(ParamSpec::matrix("table", nullptr, "m x n, row by row: table(i, j) is the value at (r_i, c_j)").required())
      .input("row", "u, looked up in row_breakpoints")
      .input("col", "v, looked up in col_breakpoints")
      .output("out", "T(u, v), the inputs' size");
}

Lookup2D::Lookup2D(const Params& params)
    : Block(params),
      rows_(params.vector("row_breakpoints")),
      cols_(params.vector("col_breakpoints")),
      table_(params.matrix("table")) {
  check_breakpoints(params, "row_breakpoints", rows_);
  check_breakpoints(params, "col_breakpoints", cols_);
  if (table_.rows() != rows_.size() || table_.cols() != cols_.size())
    throw params.error("table",
                       "is " + Size::of(table_).str() + " but the breakpoints make it " + std::to_string(rows_.size()) +
                           "x" + std::to_string(cols_.size()) + " (row_breakpoints x col_breakpoints)",
                       "one row per row breakpoint, one column per column breakpoint, written row by row");
  add_input("row");
  add_input("col");
  add_output("out");
}

void Lookup2D::infer_sizes(SizeContext& sizes) {
  const Size y = elementwise_size(sizes, "row and col have one size, or one of them is 1x1");
  for (int i = 0; i < 2; ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  sizes.set_output(0, y);
}

void Lookup2D::output(const Step&) {
  double* y = out(0).data();
  const double* us = in(0).data();
  const double* vs = in(1).data();
  const Eigen::Index count = output_size(0).count();
  const Eigen::Index m = rows_.size(), n = cols_.size();
  const double* r = rows_.data();
  const double* c = cols_.data();
  for (Eigen::Index e = 0; e < count; ++e) {
    const double u = us[e * stride_[0]], v = vs[e * stride_[1]];
    if (std::isnan(u) || std::isnan(v)) {
      y[e] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const double uc = std::clamp(u, r[0], r[m - 1]), vc = std::clamp(v, c[0], c[n - 1]);
    const Eigen::Index i = segment_of(r, m, uc), j = segment_of(c, n, vc);
    const double a = (uc - r[i]) / (r[i + 1] - r[i]), b = (vc - c[j]) / (c[j + 1] - c[j]);
    // Written so that a = 0 or b = 0 reads only the corner's own row or column exactly.
    const double low = b == 0 ? table_(i, j) : (1 - b) * table_(i, j) + b * table_(i, j + 1);
    const double high = b == 0 ? table_(i + 1, j) : (1 - b) * table_(i + 1, j) + b * table_(i + 1, j + 1);
    y[e] = a == 0 ? low : (1 - a) * low + a * high;
  }
}

}  // namespace blockrun::blocks
