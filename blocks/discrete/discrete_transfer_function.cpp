#include "blocks/discrete/discrete_transfer_function.hpp"

#include <algorithm>

namespace blockrun::blocks {

BlockInfo DiscreteTransferFunction::info() {
  BlockInfo info("DiscreteTransferFunction", "discrete",
                 "A SISO discrete transfer function b(z)/a(z), coefficients in descending powers of z. With "
                 "the numerator padded on the left with zeros to b_0..b_n and the denominator a_0..a_n: "
                 "a_0 y_k + a_1 y_{k-1} + ... + a_n y_{k-n} = b_0 u_k + b_1 u_{k-1} + ... + b_n u_{k-n}, "
                 "counting in hits of the block, with u and y zero before the first hit. Direct feedthrough "
                 "only when b_0 != 0. The denominator's first coefficient must be non-zero and its degree at "
                 "least the numerator's.");
  LinearSystem::add_transfer_function_params(info, "z");
  info.input("u", "1x1 (direct feedthrough only when b_0 != 0)").output("y", "1x1");
  return info;
}

DiscreteTransferFunction::DiscreteTransferFunction(const Params& params)
    : Block(params), tf_(TransferFunctionCoefficients::from_params(params, "z")) {
  add_input("u", /*feedthrough=*/tf_.b(0) != 0);
  add_output("y");
  declare_state();
}

void DiscreteTransferFunction::infer_sizes(SizeContext& sizes) {
  sizes.set_output(0, {1, 1});  // before the input's: loop-friendly
  const Size u = sizes.input(0);
  if (!u.is_scalar())
    throw sizes.input_error(0, "is " + u.str() + " but a DiscreteTransferFunction is SISO: its input is 1x1",
                            "for several inputs or outputs use a DiscreteStateSpace, or one transfer function "
                            "per element (Demux)");
}

void DiscreteTransferFunction::initialize() {
  past_u_ = Eigen::VectorXd::Zero(tf_.order());
  past_y_ = Eigen::VectorXd::Zero(tf_.order());
  y_ = 0;
}

void DiscreteTransferFunction::output(const Step&) {
  const Eigen::VectorXd& a = tf_.a;
  const Eigen::VectorXd& b = tf_.b;
  double rhs = b(0) != 0 ? b(0) * in(0)(0, 0) : 0.0;  // u_k is read only when it is feedthrough
  for (Eigen::Index i = 1; i < b.size(); ++i) rhs += b(i) * past_u_(i - 1);
  for (Eigen::Index i = 1; i < a.size(); ++i) rhs -= a(i) * past_y_(i - 1);
  y_ = rhs / a(0);
  out(0)(0, 0) = y_;
}

void DiscreteTransferFunction::update(const Step&) {
  const Eigen::Index n = past_u_.size();
  if (n == 0) return;
  for (Eigen::Index i = n - 1; i > 0; --i) {
    past_u_(i) = past_u_(i - 1);
    past_y_(i) = past_y_(i - 1);
  }
  past_u_(0) = in(0)(0, 0);
  past_y_(0) = y_;
}

// docs/diagram-format.md#operating-points: u_{k-1} .. u_{k-n}, then y_{k-1} .. y_{k-n}.
int DiscreteTransferFunction::discrete_state_size() const { return 2 * static_cast<int>(tf_.order()); }
void DiscreteTransferFunction::save_state(double* to) const {
  std::copy_n(past_u_.data(), past_u_.size(), to);
  std::copy_n(past_y_.data(), past_y_.size(), to + past_u_.size());
}
void DiscreteTransferFunction::restore_state(const double* from) {
  std::copy_n(from, past_u_.size(), past_u_.data());
  std::copy_n(from + past_u_.size(), past_y_.size(), past_y_.data());
}

}  // namespace blockrun::blocks
