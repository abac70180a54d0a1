#include "engine/analysis/row_norms.hpp"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#define BLOCKRUN_X86_64 1
#endif

namespace blockrun {

namespace {

// Rows go in chunks: each chunk's squares, then its largest and its roots, vectorised; the sum of
// a chunk's squared norms is taken while the next chunk's squares are made.
constexpr std::size_t kChunk = 256;

// ---- The squared roots: v[j] = sqrt(v[j]) * sqrt(v[j]), for numbers with no NaN. -------------
// A packed square root is the scalar one (IEEE 754: correctly rounded), so every width gives the
// same bits; the widest the processor has is chosen once.

void squared_roots_scalar(double* v, std::size_t count) {
  for (std::size_t j = 0; j < count; ++j) {
    const double root = std::sqrt(v[j]);
    v[j] = root * root;
  }
}

#if BLOCKRUN_X86_64
// GCC 12's _mm512_sqrt_pd starts from _mm512_undefined_pd(), which its own -Wmaybe-uninitialized
// reports (every lane is written): quiet that false warning here only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f"))) void squared_roots_avx512(double* v, std::size_t count) {
  std::size_t j = 0;
  for (; j + 8 <= count; j += 8) {
    const __m512d root = _mm512_sqrt_pd(_mm512_loadu_pd(v + j));
    _mm512_storeu_pd(v + j, _mm512_mul_pd(root, root));
  }
  squared_roots_scalar(v + j, count - j);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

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

SquaredRoots squared_roots() {
#if BLOCKRUN_X86_64
  static const SquaredRoots chosen = __builtin_cpu_supports("avx512f") ? squared_roots_avx512
                                     : __builtin_cpu_supports("avx2")  ? squared_roots_avx2
                                                                       : squared_roots_scalar;
  return chosen;
#else
  return squared_roots_scalar;
#endif
}

// ---- The largest of a chunk's squares, and whether one is a NaN. -----------------------------
// Without a NaN, the maximum is the same in any order (and a sum of squares is never -0), so
// it is taken two lanes at a time; a NaN is seen as a comparison with itself that fails.

bool largest_without_nan(const double* v, std::size_t count, double& largest) {
  std::size_t j = 0;
  double m = largest;
  bool nan = false;
#if BLOCKRUN_X86_64  // SSE2: every x86-64 has it
  __m128d lanes = _mm_set1_pd(largest), unordered = _mm_setzero_pd();
  for (; j + 2 <= count; j += 2) {
    const __m128d x = _mm_loadu_pd(v + j);
    unordered = _mm_or_pd(unordered, _mm_cmpunord_pd(x, x));
    lanes = _mm_max_pd(x, lanes);
  }
  nan = _mm_movemask_pd(unordered) != 0;
  m = std::max(_mm_cvtsd_f64(lanes), _mm_cvtsd_f64(_mm_unpackhi_pd(lanes, lanes)));
#endif
  for (; j < count; ++j) {
    nan |= v[j] != v[j];
    m = v[j] > m ? v[j] : m;
  }
  if (nan) return false;
  largest = m;
  return true;
}

// ---- Each row's sum of squares, with the previous chunk's sum. -------------------------------
// squares[j] = x_c1^2 + x_c2^2 + ... of row j, in the columns' order (the definition's 0 + x_c1^2
// is x_c1^2 exactly: a square is never -0). Interleaved with that independent work, `previous`
// (the last chunk's squared norms) is added to `sum` in row order: the one chain of dependent
// additions, which alone would hold the pass to an addition's latency per row.
template <int N>
void squares_beside_sum(const double* block, std::size_t width, const int* columns, std::size_t count, double* squares,
                        const double* previous, std::size_t previous_count, double& sum) {
  int c[N];
  std::copy(columns, columns + N, c);
  double total = sum;
  const auto square = [&](std::size_t j) {
    const double* row = block + j * width;
    double s = row[c[0]] * row[c[0]];
    for (int k = 1; k < N; ++k) s += row[c[k]] * row[c[k]];
    return s;
  };
  if (previous_count >= count) {  // a whole chunk before this one: no test per row
    for (std::size_t j = 0; j < count; ++j) {
      squares[j] = square(j);
      total += previous[j];
    }
    for (std::size_t j = count; j < previous_count; ++j) total += previous[j];
  } else {  // the first chunk, or the one after a NaN's (nothing before it waits)
    for (std::size_t j = 0; j < count; ++j) squares[j] = square(j);
    for (std::size_t j = 0; j < previous_count; ++j) total += previous[j];
  }
  sum = total;
}

void squares_beside_sum_any(const double* block, std::size_t width, const std::vector<int>& columns, std::size_t count,
                            double* squares, const double* previous, std::size_t previous_count, double& sum) {
  for (std::size_t j = 0; j < count; ++j) {
    const double* row = block + j * width;
    double s = 0;
    for (const int c : columns) s += row[c] * row[c];
    squares[j] = s;
  }
  for (std::size_t j = 0; j < previous_count; ++j) sum += previous[j];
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
    const double* block = data + from * width;
    switch (columns.size()) {
      case 1: squares_beside_sum<1>(block, width, columns.data(), count, squares, previous, pending, sum); break;
      case 2: squares_beside_sum<2>(block, width, columns.data(), count, squares, previous, pending, sum); break;
      case 3: squares_beside_sum<3>(block, width, columns.data(), count, squares, previous, pending, sum); break;
      case 4: squares_beside_sum<4>(block, width, columns.data(), count, squares, previous, pending, sum); break;
      default: squares_beside_sum_any(block, width, columns, count, squares, previous, pending, sum);
    }
    pending = 0;
    if (std::isnan(largest) || !largest_without_nan(squares, count, largest)) [[unlikely]] {
      // Row by row as the definition goes: the first NaN is kept, and it runs through the sum.
      for (std::size_t j = 0; j < count; ++j) {
        const double s = squares[j];
        if (!std::isnan(largest)) largest = s > largest || std::isnan(s) ? s : largest;
        const double norm = std::sqrt(s);
        sum += norm * norm;
      }
      continue;
    }
    roots(squares, count);
    pending = count;
  }
  const double* last = chunks[(rows - 1) / kChunk % 2];
  for (std::size_t j = 0; j < pending; ++j) sum += last[j];
  return {largest, sum};
}

}  // namespace blockrun
