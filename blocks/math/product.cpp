#include "blocks/math/product.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "blocks/common/regularity.hpp"

namespace blockrun::blocks {

BlockInfo Product::info() {
  return BlockInfo("Product", "math",
                   "Multiplies and divides its inputs, one input per character of `ops`. Element-wise "
                   "(default): y = u1 o1 u2 o2 ... element by element, a 1x1 beside larger inputs "
                   "expanded; with a single input '*' gives the product of its elements and '/' one "
                   "over that product (1x1). Matrix: y = op1(u1) * op2(u2) * ..., '/' meaning the "
                   "matrix inverse, applied by an LU solve (\"/*\": inv(u1)*u2 = u1 \\ u2, \"*/\": "
                   "u1*inv(u2) = u1 / u2); a single '*' input passes through, a single '/' input is "
                   "inverted. A '/' input whose reciprocal condition number (1-norm) is below machine "
                   "epsilon, or whose LU has a zero pivot, is singular and stops the run.")
      .param(ParamSpec::string("ops", "**",
                               "a string of * and /, one per input (\"*/\": in1 divided by in2); its length "
                               "sets the number of inputs"))
      .param(ParamSpec::choice("multiplication", {"elementwise", "matrix"}, "elementwise",
                               "elementwise: element by element; matrix: matrix products, '/' the inverse"))
      .input("in1..inN", "u_i, one per op")
      .output("out", "y");
}

namespace {
std::string ops_hint(const std::string& ops) {
  if (!ops.empty() && ops.find_first_not_of("0123456789") == std::string::npos && ops.size() < 4) {
    const int n = std::stoi(ops);
    if (n >= 1 && n <= 64) return "did you mean \"" + std::string(n, '*') + "\"?; a count of inputs is written as that many '*'";
  }
  if (ops.find_first_of("+-") != std::string::npos) return "'+' and '-' belong to a Sum block's `signs`";
  if (ops.find_first_of("xX.") != std::string::npos) {
    std::string fixed;
    for (char c : ops) fixed += (c == 'x' || c == 'X' || c == '.') ? '*' : c;
    if (fixed.find_first_not_of("*/") == std::string::npos) return "did you mean \"" + fixed + "\"?";
  }
  return "write one '*' or '/' per input, e.g. \"*/\"";
}

using regularity::norm1;

// Eigen's PartialPivLU<Matrix<double, N, N>> and its solve() written out for a fixed N, with the
// same operations in the same order, so that they give the same bits at a fraction of the cost
// (Eigen reaches its unblocked LU through dynamic-size Refs). m[c][r] is column c, row r, as
// Eigen stores the matrix. The factorisation, for k = 0 .. N-2: the pivot is the first row r >= k
// with the largest |m(r, k)| (a nan never wins); unless it is 0, rows k and r are swapped whole and
// m(k+1.., k) divided by it; then m(i, j) -= m(k, j) * m(i, k) for i, j > k. The solve: x = P b
// (the transpositions in order), then the unit lower and the upper triangle, each row's terms
// added as Eigen's unrolled sum adds them (tree_sum), then x_i /= u_ii for the upper one.
template <int N>
struct SmallLu {
  double m[N][N];
  int transpositions[N];
};

template <int N>
inline void factorize_small(const double* a, SmallLu<N>& lu) {
  auto& m = lu.m;
  std::copy_n(a, N * N, &m[0][0]);
  for (int k = 0; k + 1 < N; ++k) {
    int best = k;
    double biggest = std::abs(m[k][k]);
    for (int r = k + 1; r < N; ++r) {
      const double v = std::abs(m[k][r]);
      if (v > biggest) {
        biggest = v;
        best = r;
      }
    }
    lu.transpositions[k] = best;
    if (biggest != 0) {
      if (best != k)
        for (int c = 0; c < N; ++c) std::swap(m[c][k], m[c][best]);
      const double pivot = m[k][k];
      for (int r = k + 1; r < N; ++r) m[k][r] /= pivot;
    }
    for (int c = k + 1; c < N; ++c) {
      const double u = m[c][k];
      for (int r = k + 1; r < N; ++r) m[c][r] -= u * m[k][r];
    }
  }
  lu.transpositions[N - 1] = N - 1;
}

// terms[0] + ... + terms[Length-1] in Eigen's unrolled order: the halves added, recursively.
template <int Length>
inline double tree_sum(const double* terms) {
  if constexpr (Length == 1)
    return terms[0];
  else
    return tree_sum<Length / 2>(terms) + tree_sum<Length - Length / 2>(terms + Length / 2);
}

// Row i of the unit lower triangle: x_i -= sum_{j < i} l_ij x_j.
template <int N, int I>
inline void lower_row(const SmallLu<N>& lu, double* x) {
  if constexpr (I > 0) {
    double terms[I];
    for (int j = 0; j < I; ++j) terms[j] = lu.m[j][I] * x[j];
    x[I] -= tree_sum<I>(terms);
  }
  if constexpr (I + 1 < N) lower_row<N, I + 1>(lu, x);
}

// Row d of the upper triangle, from the last: x_d = (x_d - sum_{j > d} u_dj x_j) / u_dd.
template <int N, int D>
inline void upper_row(const SmallLu<N>& lu, double* x) {
  constexpr int count = N - 1 - D;
  if constexpr (count > 0) {
    double terms[count];
    for (int j = 0; j < count; ++j) terms[j] = lu.m[D + 1 + j][D] * x[D + 1 + j];
    x[D] -= tree_sum<count>(terms);
  }
  x[D] /= lu.m[D][D];
  if constexpr (D > 0) upper_row<N, D - 1>(lu, x);
}

// x = a \ b for an N x N a and an N-vector b (the "/*" of a Jacobian and a task velocity), by the
// same LU with partial pivoting and the same regularity test as the general path, in fixed-size
// types. Returns the reciprocal condition number, or kClearlyRegular (a lower bound of it) for a
// clearly regular a (0 for an exact zero pivot; a non-finite a is not tested and returns 1).
template <int N>
double solve_fixed(const double* a_data, const double* b_data, double* x_data) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  SmallLu<N> lu;
  factorize_small<N>(a_data, lu);
  double x[N];
  std::copy_n(b_data, N, x);
  for (int k = 0; k < N; ++k) std::swap(x[k], x[lu.transpositions[k]]);
  lower_row<N, 0>(lu, x);
  upper_row<N, N - 1>(lu, x);
  std::copy_n(x, N, x_data);
  const Eigen::Map<const Matrix> a(a_data);
  const double norm = norm1(a);
  Vector pivots;
  for (int k = 0; k < N; ++k) pivots(k) = lu.m[k][k];
  if (regularity::clearly_regular(a, norm, pivots)) return regularity::kClearlyRegular;
  if (!std::isfinite(norm)) return 1;
  for (int k = 0; k < N; ++k)
    if (pivots(k) == 0) return 0;
  const Matrix inverse = Eigen::PartialPivLU<Matrix>(a).inverse();  // not the cofactor inverse: its determinant underflows at small scales
  return 1.0 / (norm * norm1(inverse));
}

using FixedSolve = double (*)(const double*, const double*, double*);
FixedSolve fixed_solve_for(int n) {
  switch (n) {
    case 1: return &solve_fixed<1>;
    case 2: return &solve_fixed<2>;
    case 3: return &solve_fixed<3>;
    case 4: return &solve_fixed<4>;
    case 5: return &solve_fixed<5>;
    case 6: return &solve_fixed<6>;
    default: return nullptr;
  }
}
}  // namespace

Product::Product(const Params& params) : Block(params), ops_(params.string("ops")) {
  matrix_ = params.string("multiplication") == "matrix";
  if (ops_.empty()) throw params.error("ops", "is empty: a Product needs at least one input", "write one '*' or '/' per input, e.g. \"**\"");
  for (std::size_t i = 0; i < ops_.size(); ++i) {
    const char c = ops_[i];
    if (c != '*' && c != '/')
      throw params.error("ops", "\"" + ops_ + "\" has '" + std::string(1, c) + "' at position " + std::to_string(i + 1) +
                                    ": only '*' and '/' are allowed",
                         ops_hint(ops_));
    divide_.push_back(c == '/');
    add_input("in" + std::to_string(i + 1), /*feedthrough=*/true);
  }
  expand_.assign(ops_.size(), false);
  divisors_.resize(ops_.size());
  count_inputs_by({"ops", "add a '*' or '/' to `ops`"});
  add_output("out");
  declare_output_repeatable();
}

void Product::infer_sizes(SizeContext& sizes) {
  if (matrix_)
    infer_matrix(sizes);
  else
    infer_elementwise(sizes);
}

void Product::infer_elementwise(SizeContext& sizes) {
  const int n = input_count();
  if (n == 1) {
    sizes.input(0);
    return sizes.set_output(0, {1, 1});
  }
  const Size y = elementwise_size(sizes,
                                  "element-wise Product needs inputs of one size, or 1x1 beside them; "
                                  "for matrix products set multiplication: \"matrix\"");
  for (int i = 0; i < n; ++i) expand_[i] = !(sizes.input(i) == y);
  sizes.set_output(0, y);
}

void Product::infer_matrix(SizeContext& sizes) {
  const int n = input_count();
  std::string so_far;  // "inv(in1)*in2": the product chained so far, for messages
  int cols = 0;
  int max_cols = 0;
  for (int i = 0; i < n; ++i) {
    const Size s = sizes.input(i);
    const std::string& port = input_port(i).name;
    if (divide_[i] && s.rows != s.cols)
      throw sizes.input_error(i, "is " + s.str() + " (from " + sizes.source_of(i) +
                                     "): '/' (the matrix inverse) needs a square matrix",
                              "for element-wise division set multiplication: \"elementwise\"");
    if (i == 0) {
      rows_ = s.rows;
    } else if (s.rows != cols) {
      const std::string before = std::to_string(rows_) + "x" + std::to_string(cols);
      throw sizes.input_error(
          i, "is " + s.str() + " (from " + sizes.source_of(i) + ") but " +
                 (i == 1 ? so_far + " is " + before + " (from " + sizes.source_of(0) + ")"
                         : "the product so far, " + so_far + ", is " + before) +
                 ": " + port + " needs " + std::to_string(cols) + " rows",
          "in matrix mode op1(in1) * op2(in2) * ... must chain: each factor's rows equal the columns before it");
    }
    cols = s.cols;
    max_cols = std::max(max_cols, cols);
    so_far += (i ? "*" : "") + (divide_[i] ? "inv(" + port + ")" : port);
  }
  for (int i = 0; i < n; ++i) {
    if (!divide_[i]) continue;
    const int m = sizes.input(i).rows;
    divisors_[i].lu = Eigen::PartialPivLU<Eigen::MatrixXd>(m);
    divisors_[i].inverse = Eigen::MatrixXd::Zero(m, m);
    divisors_[i].identity = Eigen::MatrixXd::Identity(m, m);
  }
  // The common "/*" of a square matrix and a vector (J \ v) up to 6x6 takes a fixed-size path.
  fixed_solve_ = n == 2 && divide_[0] && !divide_[1] && sizes.input(1).cols == 1 ? fixed_solve_for(rows_) : nullptr;
  const std::size_t work = static_cast<std::size_t>(rows_) * std::max(max_cols, 1);
  work_a_.assign(work, 0.0);
  work_b_.assign(work, 0.0);
  work_t_.assign(work, 0.0);
  sizes.set_output(0, {rows_, cols});
}

void Product::output(const Step& step) {
  if (fixed_solve_) return output_fixed_solve(step);
  if (matrix_)
    output_matrix(step);
  else
    output_elementwise();
}

void Product::output_elementwise() {
  auto y = out(0);
  const int n = input_count();
  if (n == 1) {
    const auto u = in(0);
    double p = 1;
    for (Eigen::Index i = 0; i < u.size(); ++i) p *= u.data()[i];
    y(0, 0) = divide_[0] ? 1.0 / p : p;
    return;
  }
  for (int i = 0; i < n; ++i) {
    const auto u = in(i);
    if (i == 0) {
      if (expand_[0])
        y.setConstant(divide_[0] ? 1.0 / u(0, 0) : u(0, 0));
      else if (divide_[0])
        y.array() = 1.0 / u.array();
      else
        y = u;
    } else if (expand_[i]) {
      if (divide_[i])
        y.array() /= u(0, 0);
      else
        y.array() *= u(0, 0);
    } else if (divide_[i]) {
      y.array() /= u.array();
    } else {
      y.array() *= u.array();
    }
  }
}

// "/*" of a square matrix up to 6x6 and a vector: y = in1 \ in2, in fixed-size types.
void Product::output_fixed_solve(const Step& step) {
  const double rcond = fixed_solve_(in(0).data(), in(1).data(), out(0).data());
  if (!(rcond >= std::numeric_limits<double>::epsilon())) [[unlikely]]
    singular(0, step, rcond == 0, rcond);
}

void Product::factorize(int i, const Step& step) {
  Divisor& d = divisors_[i];
  const auto a = in(i);
  const double norm = norm1(a);
  d.lu.compute(a);
  if (!std::isfinite(norm)) {  // inf / nan inside: no test, IEEE carries them to the output
    d.inverse = d.lu.solve(d.identity);
    return;
  }
  const auto& lu = d.lu.matrixLU();
  const bool inverse_is_used = i == 0 && (divide_.size() == 1 || divide_[1]);
  if (!inverse_is_used && regularity::clearly_regular(a, norm, lu.diagonal())) return;  // no inverse needed
  bool zero_pivot = false;
  for (Eigen::Index k = 0; k < lu.rows(); ++k)
    if (lu(k, k) == 0) zero_pivot = true;
  double rcond = 0;
  if (!zero_pivot) {
    // rcond = 1 / (||u||_1 ||inv(u)||_1), inv(u) from the LU (also an output when the product
    // starts with it).
    d.inverse = d.lu.solve(d.identity);
    rcond = 1.0 / (norm * norm1(d.inverse));
  }
  if (zero_pivot || !(rcond >= std::numeric_limits<double>::epsilon())) singular(i, step, zero_pivot, rcond);
}

void Product::singular(int i, const Step& step, bool zero_pivot, double rcond) const {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  char detail[160];
  if (zero_pivot)
    std::snprintf(detail, sizeof detail, "its LU factorisation has a zero pivot");
  else
    std::snprintf(detail, sizeof detail, "reciprocal condition number %.3g < eps = %.3g", rcond, eps);
  throw run_failure(step, "matrix '" + input_port(i).name + "' is singular to working precision (" + detail +
                              "), so '/' (its inverse) cannot be applied");
}

void Product::output_matrix(const Step& step) {
  using Map = Eigen::Map<Eigen::MatrixXd>;
  auto y = out(0);
  const int n = input_count();
  double* cur_data = work_a_.data();
  double* next_data = work_b_.data();
  int cols = 0;  // columns of the running product, which has rows_ rows
  int i = 0;
  if (!divide_[0]) {
    if (n == 1) {
      y = in(0);
      return;
    }
    if (n == 2 && !divide_[1]) {  // u1 * u2 (B(q) tau'): the same product, straight into y
      y.noalias() = in(0) * in(1);
      return;
    }
    cols = static_cast<int>(in(0).cols());
    Map(cur_data, rows_, cols) = in(0);
    i = 1;
  } else {
    factorize(0, step);
    if (n == 1) {
      y = divisors_[0].inverse;
      return;
    }
    if (!divide_[1]) {  // inv(u1) * u2, solved
      cols = static_cast<int>(in(1).cols());
      Map(cur_data, rows_, cols) = divisors_[0].lu.solve(in(1));
      i = 2;
    } else {  // inv(u1) * inv(u2) ...: the first inverse itself is needed
      cols = rows_;
      Map(cur_data, rows_, cols) = divisors_[0].inverse;
      i = 1;
    }
  }
  for (; i < n; ++i) {
    const auto u = in(i);
    const Map cur(cur_data, rows_, cols);
    const int next_cols = static_cast<int>(u.cols());
    Map next(next_data, rows_, next_cols);
    if (!divide_[i]) {
      next.noalias() = cur * u;
    } else {
      // cur * inv(u), solved from the right with u = P^-1 L U (PartialPivLU: P u = L U):
      // W U = cur, then Z L = W, then the result is Z P. (Eigen's lu.transpose().solve()
      // allocates a mask for its in-place permutation; this does not.)
      factorize(i, step);
      const auto& lu = divisors_[i].lu;
      Map w(work_t_.data(), rows_, next_cols);
      w = cur;
      lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(w);
      lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace<Eigen::OnTheRight>(w);
      next.noalias() = w * lu.permutationP();
    }
    std::swap(cur_data, next_data);
    cols = next_cols;
  }
  y = Map(cur_data, rows_, cols);
}

}  // namespace blockrun::blocks
