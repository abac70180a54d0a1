#include "blocks/discrete/discrete_integrator.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace blockrun::blocks {

namespace {
// `value` as a matrix of `size`: a scalar is expanded, anything else must have that size.
Eigen::MatrixXd expanded(const Eigen::MatrixXd& value, Size size) {
  if (value.size() == 1) return Eigen::MatrixXd::Constant(size.rows, size.cols, value(0, 0));
  return value;
}
}  // namespace

BlockInfo DiscreteIntegrator::info() {
  return BlockInfo("DiscreteIntegrator", "discrete",
                   "Integrates its input over time, with T the block's period and K the gain. forward_euler: "
                   "y_k = x_k, x_{k+1} = x_k + K*T*u_k (not direct feedthrough: it breaks algebraic loops); "
                   "backward_euler: y_k = x_k + K*T*u_k, x_{k+1} = y_k; trapezoidal: y_k = x_k + K*T/2*u_k, "
                   "x_{k+1} = y_k + K*T/2*u_k. With lower/upper limits every right-hand side is clamped as it "
                   "is computed (x_0 included) and the next state is built from the clamped output. A "
                   "non-scalar initial sets the output's size; a scalar one is expanded to the input's.")
      .param(ParamSpec::matrix("initial", 0, "the initial state x_0; its size sets the output's (a scalar is "
                                             "expanded to the input's size)"))
      .param(ParamSpec::matrix("gain", 1, "the gain K: a scalar, or one per element of the output"))
      .param(ParamSpec::choice("method", {"forward_euler", "backward_euler", "trapezoidal"}, "forward_euler",
                               "the integration rule"))
      .param(ParamSpec::matrix("lower", nullptr, "the lower limit of the state and output: a scalar, or one per "
                                                 "element (\"-inf\": none); no limit if left out")
                 .may_be_absent()
                 .limit())
      .param(ParamSpec::matrix("upper", nullptr, "the upper limit of the state and output: a scalar, or one per "
                                                 "element (\"inf\": none); no limit if left out")
                 .may_be_absent()
                 .limit())
      .input("in", "u: the rate, the output's size (direct feedthrough except with forward_euler)")
      .output("out", "y: the integral");
}

DiscreteIntegrator::DiscreteIntegrator(const Params& params)
    : Block(params), initial_(params.matrix("initial")), gain_(params.matrix("gain")) {
  const std::string& m = params.string("method");
  method_ = m == "backward_euler" ? Method::BackwardEuler : m == "trapezoidal" ? Method::Trapezoidal : Method::ForwardEuler;
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  if (gain_.size() == 0) throw params.error("gain", "is empty", "give a number, or one number per element");
  const double inf = std::numeric_limits<double>::infinity();
  limited_ = params.given("lower") || params.given("upper");
  lower_ = params.given("lower") ? params.matrix("lower") : Eigen::MatrixXd::Constant(1, 1, -inf);
  upper_ = params.given("upper") ? params.matrix("upper") : Eigen::MatrixXd::Constant(1, 1, inf);
  if (lower_.size() == 0) throw params.error("lower", "is empty", "give a number, or one number per element");
  if (upper_.size() == 0) throw params.error("upper", "is empty", "give a number, or one number per element");

  // Every non-scalar among initial, gain, lower, upper must have one size.
  const char* sized = initial_.size() > 1 ? "initial" : nullptr;
  Size size = Size::of(initial_);
  for (auto [name, value] : {std::pair<const char*, const Eigen::MatrixXd*>{"gain", &gain_}, {"lower", &lower_},
                             {"upper", &upper_}}) {
    if (value->size() == 1) continue;
    if (sized && Size::of(*value) != size)
      throw params.error(name, "is " + Size::of(*value).str() + " but '" + sized + "' is " + size.str(),
                         "give a scalar, which applies to every element, or one value per element");
    if (!sized) sized = name, size = Size::of(*value);
  }
  for (Eigen::Index i = 0; i < lower_.size(); ++i)
    if (lower_(i) == inf)
      throw params.error("lower", "is +inf, which would hold everything at +inf", "no lower limit is \"-inf\", or leave 'lower' out");
  for (Eigen::Index i = 0; i < upper_.size(); ++i)
    if (upper_(i) == -inf)
      throw params.error("upper", "is -inf, which would hold everything at -inf", "no upper limit is \"inf\", or leave 'upper' out");
  if (lower_.size() == 1 || upper_.size() == 1 || lower_.size() == upper_.size()) {
    const Size common = lower_.size() > 1 ? Size::of(lower_) : Size::of(upper_);
    const Eigen::MatrixXd lo = expanded(lower_, common), hi = expanded(upper_, common);
    for (Eigen::Index i = 0; i < lo.size(); ++i)
      if (lo(i) > hi(i))
        throw params.error("lower",
                           "is greater than 'upper' (element " + std::to_string(i + 1) + ": " + number_text(lo(i)) +
                               " > " + number_text(hi(i)) + ")",
                           "lower and upper may have been swapped");
  }
  add_input("in", /*feedthrough=*/method_ != Method::ForwardEuler);
  add_output("out");
  declare_state();
}

void DiscreteIntegrator::infer_sizes(SizeContext& sizes) {
  // A non-scalar initial (or gain or limit) fixes the size without the input: set it first, so
  // that the block can sit in a feedback loop whose other sizes follow from this one.
  Size size = Size::of(initial_);
  bool known = initial_.size() > 1;
  for (const Eigen::MatrixXd* m : {&gain_, &lower_, &upper_})
    if (!known && m->size() > 1) size = Size::of(*m), known = true;
  if (known) sizes.set_output(0, size);
  const Size u = sizes.input(0);
  if (!known) {
    sizes.set_output(0, u);
    return;
  }
  if (u != size)
    throw sizes.input_error(0, "is " + u.str() + " but the integrator's state is " + size.str() +
                                   (initial_.size() > 1 ? " (the size of 'initial')" : " (the size of its gain or limits)"),
                            "the input is the state's rate: give it the state's size");
}

void DiscreteIntegrator::initialize() {
  const Size size = output_size(0);
  const double T = period();
  const double factor = method_ == Method::Trapezoidal ? T / 2 : T;
  h_ = expanded(gain_, size) * factor;
  lo_ = expanded(lower_, size);
  hi_ = expanded(upper_, size);
  x_ = expanded(initial_, size);
  if (limited_) x_ = x_.cwiseMax(lo_).cwiseMin(hi_);
  out(0) = x_;
}

void DiscreteIntegrator::output(const Step&) {
  auto y = out(0);
  if (method_ == Method::ForwardEuler) {
    y = x_;
    return;
  }
  const auto u = in(0);
  if (limited_)
    y = (x_ + h_.cwiseProduct(u)).cwiseMax(lo_).cwiseMin(hi_);
  else
    y = x_ + h_.cwiseProduct(u);
}

void DiscreteIntegrator::update(const Step&) {
  const auto u = in(0);
  // forward_euler: x_{k+1} = clamp(x_k + K*T*u_k); backward_euler: x_{k+1} = y_k, the same sum;
  // trapezoidal: y_k = clamp(x_k + h*u_k), then x_{k+1} = clamp(y_k + h*u_k). Element by element,
  // so each line may write x_ in place.
  if (limited_) {
    x_ = (x_ + h_.cwiseProduct(u)).cwiseMax(lo_).cwiseMin(hi_);
    if (method_ == Method::Trapezoidal) x_ = (x_ + h_.cwiseProduct(u)).cwiseMax(lo_).cwiseMin(hi_);
  } else {
    x_ += h_.cwiseProduct(u);
    if (method_ == Method::Trapezoidal) x_ += h_.cwiseProduct(u);
  }
}

}  // namespace blockrun::blocks
