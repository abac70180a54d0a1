#include "blocks/discrete/discrete_integrator.hpp"

#include <algorithm>

#include "blocks/common/elementwise.hpp"
#include "blocks/common/limits.hpp"
#include "blocks/common/state_size.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace blockrun::blocks {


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
      .param(Limits::lower_spec("the state and output"))
      .param(Limits::upper_spec("the state and output"))
      .input("in", "u: the rate, the output's size (direct feedthrough except with forward_euler)")
      .output("out", "y: the integral");
}

DiscreteIntegrator::DiscreteIntegrator(const Params& params)
    : Block(params), initial_(params.matrix("initial")), gain_(params.matrix("gain")) {
  const std::string& m = params.string("method");
  method_ = m == "backward_euler" ? Method::BackwardEuler : m == "trapezoidal" ? Method::Trapezoidal : Method::ForwardEuler;
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  if (gain_.size() == 0) throw params.error("gain", "is empty", "give a number, or one number per element");
  const Limits limits = Limits::read(params);
  limited_ = limits.given;
  lower_ = limits.lower;
  upper_ = limits.upper;
  // Every non-scalar among initial, gain, lower, upper must have one size.
  common_size(params, {{"initial", &initial_}, {"gain", &gain_}, {"lower", &lower_}, {"upper", &upper_}});
  add_input("in", /*feedthrough=*/method_ != Method::ForwardEuler);
  add_output("out");
  declare_state();
}

void DiscreteIntegrator::infer_sizes(SizeContext& sizes) {
  infer_state_size(sizes, initial_, {&gain_, &lower_, &upper_}, " (the size of 'initial')",
                   " (the size of its gain or limits)");
}

void DiscreteIntegrator::initialize() {
  const Size size = output_size(0);
  const double T = period();
  const double factor = method_ == Method::Trapezoidal ? T / 2 : T;
  expand_into(h_, gain_, size);
  h_ *= factor;
  expand_into(lo_, lower_, size);
  expand_into(hi_, upper_, size);
  expand_into(x_, initial_, size);
  if (limited_) x_ = x_.cwiseMax(lo_).cwiseMin(hi_);
  out(0) = x_;
}

// Without limits, plain loops over the block's own storage and the ports (elementwise.hpp), with
// the operations of the matrix expressions they stand for: y = x, y = x + h u, x = x + h u. The
// limits' code is kept out of these functions, which then need no stack frame.
void DiscreteIntegrator::output(const Step&) {
  if (method_ == Method::ForwardEuler) return copy_elements(x_.data(), x_.size(), out(0).data());
  if (limited_) return output_limited();
  add_scaled_elements(x_.data(), h_.data(), in(0).data(), x_.size(), out(0).data());
}

void DiscreteIntegrator::update(const Step&) {
  // forward_euler: x_{k+1} = clamp(x_k + K*T*u_k); backward_euler: x_{k+1} = y_k, the same sum;
  // trapezoidal: y_k = clamp(x_k + h*u_k), then x_{k+1} = clamp(y_k + h*u_k). Element by element,
  // so each line may write x_ in place.
  if (limited_) return update_limited();
  const double* const u = in(0).data();
  add_scaled_elements_in_place(h_.data(), u, x_.size(), x_.data());
  if (method_ == Method::Trapezoidal) add_scaled_elements_in_place(h_.data(), u, x_.size(), x_.data());
}

[[gnu::noinline]] void DiscreteIntegrator::output_limited() {
  out(0) = (x_ + h_.cwiseProduct(in(0))).cwiseMax(lo_).cwiseMin(hi_);
}

[[gnu::noinline]] void DiscreteIntegrator::update_limited() {
  const auto u = in(0);
  x_ = (x_ + h_.cwiseProduct(u)).cwiseMax(lo_).cwiseMin(hi_);
  if (method_ == Method::Trapezoidal) x_ = (x_ + h_.cwiseProduct(u)).cwiseMax(lo_).cwiseMin(hi_);
}

// docs/diagram-format.md#operating-points: x_k.
int DiscreteIntegrator::discrete_state_size() const { return static_cast<int>(output_size(0).count()); }
void DiscreteIntegrator::save_state(double* to) const { std::copy_n(x_.data(), x_.size(), to); }
void DiscreteIntegrator::restore_state(const double* from) { std::copy_n(from, x_.size(), x_.data()); }

}  // namespace blockrun::blocks
