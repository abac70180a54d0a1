// The Euclidean norms of a log's rows, reduced in one pass for the sweeps' max_norm and rms_norm
// metrics (docs/sweeps.md): a case's cost beyond its run is mostly this pass over its rows.
#pragma once

#include <cstddef>
#include <vector>

namespace blockrun {

struct RowNorms {
  double largest_square = 0;  // max_norm's square: the largest row's 0 + x1^2 + x2^2 + ...
  double sum_of_squares = 0;  // rms_norm's sum: each row's norm squared, sqrt(s) * sqrt(s), added in row order
};

// Over `rows` rows of `width` values from `data` (row-major), the values at `columns` of each:
// every number the row-by-row definition gives, bit for bit (a NaN stays as it first comes, -NaN
// included), computed in chunks with packed square roots (AVX-512 or AVX2 where the processor
// has them) and the sum of the squared norms kept in row order. `rows` > 0.
RowNorms reduce_row_norms(const double* data, std::size_t rows, std::size_t width, const std::vector<int>& columns);

}  // namespace blockrun
