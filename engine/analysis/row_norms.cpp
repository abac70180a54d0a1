#include "engine/analysis/row_norms.hpp"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define BLOCKRUN_X86 1
#endif

namespace blockrun {

namespace {

constexpr std::size_t kChunk = 256;

// v[j] = sqrt(v[j]) * sqrt(v[j]), numbers with no NaN. A packed square root is the scalar one
// (IEEE 754: correctly rounded), so every width gives the same bits.
void squared_roots_scalar(double* v, std::size_t count) {
  for (std::size_t j = 0; j < count; ++j) {
    const double root = std::sqrt(v[j]);
    v[j] = root * root;
  }
}

#if BLOCKRUN_X86
__attribute__((target("avx512f"))) void squared_roots_avx512(double* v, std::size_t count) {
  std::size_t j = 0;
  for (; j + 8 <= count; j += 8) {
    const __m512d root = _mm512_sqrt_pd(_mm512_loadu_pd(v + j));
    _mm512_storeu_pd(v + j, _mm512_mul_pd(root, root));
  }
  squared_roots_scalar(v + j, count - j);
}

__attribute__((target("avx2"))) void squared_roots_avx2(double* v, std::size_t count) {
  std::size_t j = 0;
  for (; j + 4 <= count; j += 4) {
    const __m256d root = _mm256_sqrt_pd(_mm256_loadu_pd(v + j));
    _mm256_storeu_pd(v + j, _mm256_mul_pd(root, root));
  }
  squared_roots_scalar(v + j, count - j);
}
#endif

using SquaredRoots = void (*)(double*, std::size_t);

// The widest the processor runs, chosen once.
SquaredRoots squared_roots() {
#if BLOCKRUN_X86
  static const SquaredRoots chosen = __builtin_cpu_supports("avx512f") ? squared_roots_avx512
                                     : __builtin_cpu_supports("avx2")  ? squared_roots_avx2
                                                                       : squared_roots_scalar;
  return chosen;
#else
  return squared_roots_scalar;
#endif
}

// Each row's sum of squares 0 + x_c1^2 + x_c2^2 + ... in the columns' order, into squares[j]; the
// largest of them so far in `largest` (a sum of squares is never -0, so with no NaN any order of
// comparisons gives the same), whether there was a NaN in `nan`. And, interleaved with that
// independent work, the previous chunk's squared norms added to `sum` in row order: the one chain
// of dependent additions, which alone would hold the loop to an addition's latency per row.
template <int N>
void squares_and_sum(const double* block, std::size_t width, const int* columns, std::size_t count, double* squares,
                     const double* previous, std::size_t previous_count, double& largest, bool& nan, double& sum) {
  double m = largest, total = sum;
  bool any_nan = false;
  for (std::size_t j = 0; j < count; ++j) {
    const double* row = block + j * width;
    double s = 0;
    for (int c = 0; c < N; ++c) s += row[columns[c]] * row[columns[c]];
    squares[j] = s;
    any_nan |= s != s;
    m = s > m ? s : m;
    if (j < previous_count) total += previous[j];
  }
  for (std::size_t j = count; j < previous_count; ++j) total += previous[j];
  largest = m;
  nan = any_nan;
  sum = total;
}

// The same for any number of columns.
void squares_and_sum_any(const double* block, std::size_t width, const std::vector<int>& columns, std::size_t count,
                         double* squares, const double* previous, std::size_t previous_count, double& largest, bool& nan,
                         double& sum) {
  nan = false;
  for (std::size_t j = 0; j < count; ++j) {
    const double* row = block + j * width;
    double s = 0;
    for (const int c : columns) s += row[c] * row[c];
    squares[j] = s;
    nan |= s != s;
    largest = s > largest ? s : largest;
    if (j < previous_count) sum += previous[j];
  }
  for (std::size_t j = count; j < previous_count; ++j) sum += previous[j];
}

}  // namespace

RowNorms reduce_row_norms(const double* data, std::size_t rows, std::size_t width, const std::vector<int>& columns) {
  const SquaredRoots roots = squared_roots();
  double largest = -INFINITY, sum = 0.0;
  double chunks[2][kChunk];
  std::size_t pending = 0;  // rows of the previous chunk whose squared norms wait to be added
  for (std::size_t from = 0, k = 0; from < rows; from += kChunk, ++k) {
    const std::size_t count = std::min(kChunk, rows - from);
    double* squares = chunks[k % 2];
    const double* previous = chunks[(k + 1) % 2];
    double chunk_largest = largest;
    bool nan = false;
    const double* block = data + from * width;
    switch (columns.size()) {
      case 1: squares_and_sum<1>(block, width, columns.data(), count, squares, previous, pending, chunk_largest, nan, sum); break;
      case 2: squares_and_sum<2>(block, width, columns.data(), count, squares, previous, pending, chunk_largest, nan, sum); break;
      case 3: squares_and_sum<3>(block, width, columns.data(), count, squares, previous, pending, chunk_largest, nan, sum); break;
      case 4: squares_and_sum<4>(block, width, columns.data(), count, squares, previous, pending, chunk_largest, nan, sum); break;
      default: squares_and_sum_any(block, width, columns, count, squares, previous, pending, chunk_largest, nan, sum);
    }
    pending = 0;
    if (nan || std::isnan(largest)) [[unlikely]] {
      // Row by row as the definition goes: the first NaN is kept, and it runs through the sum.
      for (std::size_t j = 0; j < count; ++j) {
        const double s = squares[j];
        if (!std::isnan(largest)) largest = s > largest || std::isnan(s) ? s : largest;
        const double norm = std::sqrt(s);
        sum += norm * norm;
      }
      continue;
    }
    largest = chunk_largest;
    roots(squares, count);
    pending = count;
  }
  const double* last = chunks[(rows - 1) / kChunk % 2];
  for (std::size_t j = 0; j < pending; ++j) sum += last[j];
  return {largest, sum};
}

}  // namespace blockrun
