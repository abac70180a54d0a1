#include "blocks/common/linear_system.hpp"

namespace blockrun::blocks {

namespace {

std::string size_text(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

// One dimension of the system (n, m or p): its value and the matrix that set it.
struct Dimension {
  Eigen::Index value = 0;
  const char* from = "";
};

// Refuses matrix `name` of `sys` unless it is rows x cols, naming the dimension that does not fit
// and the matrix that set it; a row written as a column, or a transposed matrix, gets a hint.
void expect_size(const Params& params, const char* name, const Eigen::MatrixXd& M, const Dimension& rows, const char* r,
                 const Dimension& cols, const char* c, const LinearSystem& sys) {
  if (M.rows() == rows.value && M.cols() == cols.value) return;
  const bool rows_bad = M.rows() != rows.value;
  const Dimension& bad = rows_bad ? rows : cols;
  const Eigen::MatrixXd& source = bad.from[0] == 'A' ? sys.A : bad.from[0] == 'B' ? sys.B : sys.C;
  const std::string message = "is " + size_text(M) + " but must be " + r + " x " + c + " = " +
                              std::to_string(rows.value) + "x" + std::to_string(cols.value) + ": " +
                              (rows_bad ? r : c) + " = " + std::to_string(bad.value) + " from '" + bad.from +
                              "' (which is " + size_text(source) + ")";
  std::string hint = "the sizes are A: n x n, B: n x m, C: p x n, D: p x m";
  const bool transpose_fits = M.rows() == cols.value && M.cols() == rows.value;
  const bool column_for_a_row = M.cols() == 1 && M.rows() == cols.value && cols.value > 1;  // C: [1, 0]
  if (transpose_fits || column_for_a_row)
    hint = "did you mean its transpose? A row is written [[a, b]]; [a, b] is a column. " + hint;
  throw params.error(name, message, hint);
}

}  // namespace

void LinearSystem::add_state_space_params(BlockInfo& info) {
  info.param(ParamSpec::matrix("A", nullptr, "the state matrix, n x n").required())
      .param(ParamSpec::matrix("B", nullptr, "the input matrix, n x m").required())
      .param(ParamSpec::matrix("C", nullptr, "the output matrix, p x n (a row is written [[c1, c2]])").required())
      .param(ParamSpec::matrix("D", 0, "the feedthrough matrix, p x m (default: zeros)"))
      .param(ParamSpec::vector("initial", 0, "the initial state x_0, n x 1 (a scalar: every state)"));
}

void LinearSystem::add_transfer_function_params(BlockInfo& info, const std::string& variable) {
  info.param(ParamSpec::vector("numerator", nullptr, "the numerator's coefficients, in descending powers of " + variable)
                 .required())
      .param(ParamSpec::vector("denominator", nullptr,
                               "the denominator's coefficients, in descending powers of " + variable +
                                   " (the first one non-zero)")
                 .required());
}

LinearSystem LinearSystem::from_state_space(const Params& params) {
  LinearSystem s;
  s.A = params.matrix("A");
  s.B = params.matrix("B");
  s.C = params.matrix("C");
  if (s.A.rows() != s.A.cols())
    throw params.error("A", "is " + size_text(s.A) + " but must be square (n x n)",
                       "A is the state matrix: one row and one column per state");
  const Dimension n{s.A.rows(), "A"}, m{s.B.cols(), "B"}, p{s.C.rows(), "C"};
  expect_size(params, "B", s.B, n, "n", m, "m", s);
  expect_size(params, "C", s.C, p, "p", n, "n", s);
  const Eigen::MatrixXd& d = params.matrix("D");
  // D left out, or a scalar 0 for a system that is not SISO: zeros of p x m.
  if (!params.given("D") || (d.size() == 1 && d(0, 0) == 0)) s.D = Eigen::MatrixXd::Zero(p.value, m.value);
  else s.D = d;
  expect_size(params, "D", s.D, p, "p", m, "m", s);
  const Eigen::MatrixXd& x0 = params.matrix("initial");
  if (x0.size() == 1) {
    s.initial = Eigen::VectorXd::Constant(n.value, x0(0, 0));
  } else if (x0.cols() == 1 && x0.rows() == n.value) {
    s.initial = x0.col(0);
  } else {
    throw params.error("initial", "is " + size_text(x0) + " but the system has n = " + std::to_string(n.value) + " states",
                       "give " + std::to_string(n.value) + " numbers (one per state), or a scalar for all of them");
  }
  return s;
}

TransferFunctionCoefficients TransferFunctionCoefficients::from_params(const Params& params, const std::string& variable) {
  Eigen::VectorXd num = params.vector("numerator");
  const Eigen::VectorXd den = params.vector("denominator");
  if (den.size() == 0 || (den.array() == 0).all())
    throw params.error("denominator", "is zero", "give the coefficients of a non-zero polynomial in " + variable);
  if (den(0) == 0)
    throw params.error("denominator", "starts with 0", "drop the leading zeros: the first coefficient is the highest power's");
  if (num.size() == 0)
    throw params.error("numerator", "is empty", "give at least one coefficient, e.g. [1]");
  Eigen::Index lead = 0;  // the numerator's leading zeros do not count in its degree
  while (lead + 1 < num.size() && num(lead) == 0) ++lead;
  num = num.tail(num.size() - lead).eval();
  const Eigen::Index n = den.size() - 1;
  if (num.size() - 1 > n)
    throw params.error("numerator",
                       "has degree " + std::to_string(num.size() - 1) + ", above the denominator's " + std::to_string(n) +
                           ": the transfer function is not proper",
                       "the numerator's degree must not exceed the denominator's");
  TransferFunctionCoefficients tf;
  tf.a = den;
  tf.b = Eigen::VectorXd::Zero(n + 1);
  tf.b.tail(num.size()) = num;
  return tf;
}

LinearSystem LinearSystem::controllable_canonical(const TransferFunctionCoefficients& tf) {
  const Eigen::Index n = tf.order();
  // Normalised so that a_0 = 1.
  const Eigen::VectorXd a = tf.a / tf.a(0);
  const Eigen::VectorXd b = tf.b / tf.a(0);
  LinearSystem s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.D = Eigen::MatrixXd::Constant(1, 1, b(0));
  for (Eigen::Index i = 0; i < n; ++i) {
    s.A(0, i) = -a(i + 1);
    if (i + 1 < n) s.A(i + 1, i) = 1;
    s.C(0, i) = b(i + 1) - a(i + 1) * b(0);
  }
  if (n > 0) s.B(0, 0) = 1;
  s.initial = Eigen::VectorXd::Zero(n);
  return s;
}

}  // namespace blockrun::blocks
