#include "blocks/linear_system.hpp"

namespace blockrun::blocks {

namespace {

std::string size_text(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

void expect_size(const Params& params, const char* name, const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                 const std::string& why) {
  if (m.rows() == rows && m.cols() == cols) return;
  throw params.error(name, "is " + size_text(m.rows(), m.cols()) + " but must be " + size_text(rows, cols) + " (" + why + ")",
                     "A is n x n, B n x m, C p x n, D p x m for n states, m inputs, p outputs");
}

}  // namespace

void LinearSystem::add_state_space_params(BlockInfo& info) {
  info.param(ParamSpec::matrix("A", nullptr, "the state matrix, n x n").required())
      .param(ParamSpec::matrix("B", nullptr, "the input matrix, n x m").required())
      .param(ParamSpec::matrix("C", nullptr, "the output matrix, p x n").required())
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
  const Eigen::Index n = s.A.rows(), m = s.B.cols(), p = s.C.rows();
  expect_size(params, "A", s.A, n, n, "it must be square");
  expect_size(params, "B", s.B, n, m, "A has " + std::to_string(n) + " rows");
  expect_size(params, "C", s.C, p, n, "A has " + std::to_string(n) + " columns");
  const Eigen::MatrixXd& d = params.matrix("D");
  if (!params.given("D") || (d.size() == 1 && d(0, 0) == 0 && (p != 1 || m != 1)))
    s.D = Eigen::MatrixXd::Zero(p, m);
  else
    s.D = d;
  expect_size(params, "D", s.D, p, m, "C has " + std::to_string(p) + " rows and B " + std::to_string(m) + " columns");
  const Eigen::VectorXd x0 = params.vector("initial");
  if (x0.size() == 1) s.initial = Eigen::VectorXd::Constant(n, x0(0));
  else s.initial = x0;
  if (s.initial.size() != n)
    throw params.error("initial", "has " + std::to_string(x0.size()) + " elements but A has " + std::to_string(n) + " states",
                       "give one value per state, or a scalar for all");
  return s;
}

LinearSystem LinearSystem::from_transfer_function(const Params& params, const std::string& variable) {
  Eigen::VectorXd num = params.vector("numerator");
  const Eigen::VectorXd den = params.vector("denominator");
  if (den.size() == 0 || (den.array() == 0).all())
    throw params.error("denominator", "is zero", "give the coefficients of a non-zero polynomial in " + variable);
  if (den(0) == 0)
    throw params.error("denominator", "starts with 0", "drop the leading zeros: the first coefficient is the highest power's");
  Eigen::Index lead = 0;  // the numerator's leading zeros do not count in its degree
  while (lead + 1 < num.size() && num(lead) == 0) ++lead;
  num = num.tail(num.size() - lead).eval();
  const Eigen::Index n = den.size() - 1;
  if (num.size() - 1 > n)
    throw params.error("numerator",
                       "has degree " + std::to_string(num.size() - 1) + ", above the denominator's " + std::to_string(n) +
                           ": the transfer function is not proper",
                       "the numerator's degree must not exceed the denominator's");
  // Normalised so that a_0 = 1; the numerator padded on the left to b_0..b_n.
  const Eigen::VectorXd a = den / den(0);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(num.size()) = num / den(0);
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
