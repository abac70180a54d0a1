#include "engine/analysis/row_norms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace blockrun {
namespace {

// The definition, row by row: each row's 0 + x_c1^2 + x_c2^2 + ..., the first NaN kept as the
// largest, and sqrt(s) * sqrt(s) summed in row order.
RowNorms row_by_row(const std::vector<double>& data, std::size_t width, const std::vector<int>& columns) {
  RowNorms r{-std::numeric_limits<double>::infinity(), 0.0};
  for (std::size_t k = 0; k * width < data.size(); ++k) {
    double s = 0;
    for (int c : columns) s += data[k * width + c] * data[k * width + c];
    if (!std::isnan(r.largest_square)) r.largest_square = s > r.largest_square || std::isnan(s) ? s : r.largest_square;
    const double norm = std::sqrt(s);
    r.sum_of_squares += norm * norm;
  }
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// NaN for NaN: which of two NaNs an addition passes on (and so its sign) is the compiler's choice
// of operand order, not the definition's.
bool same_value(double a, double b) { return std::isnan(a) ? std::isnan(b) : same_bits(a, b); }

// Every row count from 1 to 40 and across chunks (the packed widths' remainders, the chunks' ends),
// rows of 4 values of which columns 3, 1, 2 in that order, in many magnitudes: bit for bit.
TEST(RowNorms, AreTheRowByRowDefinitionsBitForBit) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const std::vector<int> columns = {3, 1, 2};
  std::vector<std::size_t> counts;
  for (std::size_t n = 1; n <= 40; ++n) counts.push_back(n);
  for (std::size_t n : {255, 256, 257, 511, 512, 513, 5001}) counts.push_back(n);
  for (const std::size_t n : counts) {
    std::vector<double> data(n * 4);
    for (double& v : data) v = std::ldexp(mantissa(random), exponent(random));
    const RowNorms got = reduce_row_norms(data.data(), n, 4, columns), want = row_by_row(data, 4, columns);
    EXPECT_TRUE(same_bits(got.largest_square, want.largest_square)) << n << " rows";
    EXPECT_TRUE(same_bits(got.sum_of_squares, want.sum_of_squares)) << n << " rows";
  }
}

// The columns' order counts: this row's square is 1 + 2 ulp summed as 1, b^2, b^2 and 1 + 1 ulp
// summed backwards, and it is the largest.
TEST(RowNorms, SumEachRowInTheColumnsOrder) {
  std::vector<double> data(300 * 3, 0.25);
  const double b = 0x1.8p-27;
  data[200 * 3 + 0] = 1;
  data[200 * 3 + 1] = b;
  data[200 * 3 + 2] = b;
  EXPECT_EQ(reduce_row_norms(data.data(), 300, 3, {0, 1, 2}).largest_square, 1 + 0x1p-51);
  EXPECT_EQ(reduce_row_norms(data.data(), 300, 3, {2, 1, 0}).largest_square, 1 + 0x1p-52);
}

// A NaN of either sign, an inf, in the first, a middle and the last chunk: as the definition has
// them (the first NaN kept as the largest, with its sign).
TEST(RowNorms, NaNAndInfAreTheDefinitionsToo) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double odd : {std::nan(""), -std::nan(""), inf, -inf})
    for (const std::size_t at : {0, 300, 999}) {
      std::vector<double> data(1000 * 2);
      for (std::size_t k = 0; k < data.size(); ++k) data[k] = 0.001 * static_cast<double>(k % 37);
      data[at * 2 + 1] = odd;
      data[(at + 1) % 1000 * 2 + 1] = -std::nan("");  // a second NaN: the first one stays
      const RowNorms got = reduce_row_norms(data.data(), 1000, 2, {0, 1}), want = row_by_row(data, 2, {0, 1});
      EXPECT_TRUE(same_bits(got.largest_square, want.largest_square)) << odd << " at " << at;
      EXPECT_TRUE(same_value(got.sum_of_squares, want.sum_of_squares)) << odd << " at " << at;
    }
}

}  // namespace
}  // namespace blockrun
