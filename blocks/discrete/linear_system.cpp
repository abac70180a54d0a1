#include "blocks/discrete/linear_system.hpp"

#include "engine/error.hpp"

namespace blockrun::blocks {

namespace {
std::string size_text(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

// One dimension of the system (n, m or p): its value and the matrix that set it ("" when defaulted).
struct Dimension {
  Eigen::Index value = 0;
  std::string from;
  std::string text(const char* letter) const {
    return std::string(letter) + " = " + std::to_string(value) + (from.empty() ? " (the default)" : " from '" + from + "'");
  }
};
}  // namespace

StateSpaceMatrices state_space_matrices(const Params& params) {
  const char* names[] = {"A", "B", "C", "D"};
  Eigen::MatrixXd given[4];
  bool has[4];
  for (int i = 0; i < 4; ++i) {
    has[i] = params.has(names[i]);
    if (!has[i]) continue;
    given[i] = params.matrix(names[i]);
    if (given[i].size() == 0) throw params.error(names[i], "is empty", "give a matrix, or leave it out for zeros");
  }
  const Eigen::MatrixXd &A = given[0], &B = given[1], &C = given[2], &D = given[3];
  if (has[0] && A.rows() != A.cols())
    throw params.error("A", "is " + size_text(A) + " but must be square (n x n)",
                       "A is the state matrix: one row and one column per state");

  Dimension n, m, p;
  if (has[0]) n = {A.rows(), "A"};
  else if (has[1]) n = {B.rows(), "B"};
  else if (has[2]) n = {C.cols(), "C"};
  if (has[1]) m = {B.cols(), "B"};
  else if (has[3]) m = {D.cols(), "D"};
  else m = {1, ""};
  if (has[2]) p = {C.rows(), "C"};
  else if (has[3]) p = {D.rows(), "D"};
  else p = {1, ""};

  // Refuses `name` unless it is rows x cols; names the matrices that set each size.
  auto expect = [&](int i, const Dimension& rows, const char* r, const Dimension& cols, const char* c) {
    const Eigen::MatrixXd& M = given[i];
    if (M.rows() == rows.value && M.cols() == cols.value) return;
    const std::string want = std::to_string(rows.value) + "x" + std::to_string(cols.value);
    std::string message = "is " + size_text(M) + " but must be " + r + " x " + c + " = " + want + ": ";
    const bool rows_bad = M.rows() != rows.value;
    const Dimension& bad = rows_bad ? rows : cols;
    const std::string& source = bad.from;
    message += bad.text(rows_bad ? r : c);
    if (!source.empty()) {
      const Eigen::MatrixXd& S = given[source[0] - 'A'];
      message += " (which is " + size_text(S) + ")";
    }
    std::string hint = "the sizes are A: n x n, B: n x m, C: p x n, D: p x m";
    const bool transpose_fits = M.rows() == cols.value && M.cols() == rows.value;
    const bool column_for_a_row = M.cols() == 1 && M.rows() == cols.value && cols.value > 1;
    if (transpose_fits || column_for_a_row)
      hint = std::string("did you mean its transpose? A row is written [[a, b]]; [a, b] is a column. ") + hint;
    throw params.error(names[i], message, hint);
  };
  if (has[1]) expect(1, n, "n", m, "m");
  if (has[2]) expect(2, p, "p", n, "n");
  if (has[3]) expect(3, p, "p", m, "m");

  StateSpaceMatrices s;
  s.A = has[0] ? A : Eigen::MatrixXd::Zero(n.value, n.value);
  s.B = has[1] ? B : Eigen::MatrixXd::Zero(n.value, m.value);
  s.C = has[2] ? C : Eigen::MatrixXd::Zero(p.value, n.value);
  s.D = has[3] ? D : Eigen::MatrixXd::Zero(p.value, m.value);
  return s;
}

Eigen::VectorXd initial_state(const Params& params, const std::string& name, int n) {
  const Eigen::MatrixXd& x0 = params.matrix(name);
  if (x0.size() == 1) {
    if (n == 0 && params.given(name) && x0(0, 0) != 0)
      throw params.error(name, "is given but the system has no state (n = 0)", "leave 'initial' out");
    return Eigen::VectorXd::Constant(n, x0(0, 0));
  }
  if (x0.cols() != 1 || x0.rows() != n)
    throw params.error(name, "is " + size_text(x0) + " but the system has n = " + std::to_string(n) + " states",
                       "give " + std::to_string(n) + " numbers (one per state), or a scalar for all of them");
  return x0;
}

TransferFunctionCoefficients transfer_function_coefficients(const Params& params, const std::string& variable) {
  const Eigen::VectorXd num = params.vector("numerator");
  const Eigen::VectorXd den = params.vector("denominator");
  if (num.size() == 0) throw params.error("numerator", "is empty", "give the coefficients in descending powers of " + variable);
  if (den.size() == 0) throw params.error("denominator", "is empty", "give the coefficients in descending powers of " + variable);
  if (den(0) == 0) {
    std::string hint = "the coefficients are in descending powers of " + variable + ": the first is the leading one";
    if (den.size() > 1) hint += "; drop the leading zero";
    throw params.error("denominator", "starts with 0: its first (leading) coefficient must be non-zero", hint);
  }
  Eigen::Index lead = 0;  // the numerator's leading zeros do not change the polynomial
  while (lead + 1 < num.size() && num(lead) == 0) ++lead;
  const Eigen::Index num_degree = num.size() - 1 - lead, den_degree = den.size() - 1;
  if (num_degree > den_degree)
    throw params.error("numerator",
                       "has degree " + std::to_string(num_degree) + ", above the denominator's " +
                           std::to_string(den_degree) + ": the transfer function is improper (not causal)",
                       "the denominator's degree must be >= the numerator's; coefficients are in descending powers "
                       "of " + variable);
  TransferFunctionCoefficients tf;
  tf.a = den;
  tf.b = Eigen::VectorXd::Zero(den.size());
  tf.b.tail(num_degree + 1) = num.tail(num_degree + 1);
  return tf;
}

StateSpaceMatrices controllable_canonical(const TransferFunctionCoefficients& tf) {
  const int n = tf.order();
  const double a0 = tf.a(0);
  const Eigen::VectorXd a = tf.a / a0, b = tf.b / a0;
  StateSpaceMatrices s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.D = Eigen::MatrixXd::Constant(1, 1, b(0));
  for (int i = 0; i < n; ++i) {
    s.A(0, i) = -a(i + 1);
    if (i + 1 < n) s.A(i + 1, i) = 1;
    s.C(0, i) = b(i + 1) - a(i + 1) * b(0);
  }
  if (n > 0) s.B(0, 0) = 1;
  return s;
}

}  // namespace blockrun::blocks
