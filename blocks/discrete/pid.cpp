#include "blocks/discrete/pid.hpp"

#include <algorithm>

#include "blocks/common/limits.hpp"
#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo PID::info() {
  return BlockInfo("PID", "discrete",
                   "A PID controller with a filtered derivative and clamping anti-windup, element by element on "
                   "e. Continuous form (no sample_time, under a continuous solver): states x, z with x' = e, z' = "
                   "N (e - z), u_raw = P e + I x + D N (e - z), evaluated at every time the solver asks. Discrete "
                   "form (a sample_time, or the solver discrete; period T): u_raw = P e_k + I x_k + D N (e_k - "
                   "z_k), x_{k+1} = x_k + T e_k, z_{k+1} = z_k + T N (e_k - z_k). In both u = min(max(u_raw, "
                   "lower), upper), and while u_raw is outside the limits and I*e has the sign that drives it "
                   "further out, the integrator holds (x' = 0, x_{k+1} = x_k). Direct feedthrough. With D != 0 "
                   "the discrete filter needs T*N <= 2 to be stable (refused otherwise).")
      .param(ParamSpec::number("P", 1, "the proportional gain"))
      .param(ParamSpec::number("I", 0, "the integral gain"))
      .param(ParamSpec::number("D", 0, "the derivative gain"))
      .param(ParamSpec::number("N", 100, "the derivative filter's coefficient (rad/s), >= 0"))
      .param(ParamSpec::matrix("filter_initial", 0, "z_0, the filter's initial state: a scalar or e's size"))
      .param(ParamSpec::matrix("initial", 0, "x_0, the integrator's initial state: a scalar or e's size"))
      .param(ParamSpec::number("lower", nullptr, "the lower output limit (\"-inf\": none); no limit if left out")
                 .may_be_absent()
                 .limit())
      .param(ParamSpec::number("upper", nullptr, "the upper output limit (\"inf\": none); no limit if left out")
                 .may_be_absent()
                 .limit())
      .input("e", "the error, any size (direct feedthrough)")
      .output("u", "the control, e's size");
}

PID::PID(const Params& params)
    : Block(params),
      p_(params.number("P")),
      i_(params.number("I")),
      d_(params.number("D")),
      n_(params.number("N")),
      initial_(params.matrix("initial")),
      filter_initial_(params.matrix("filter_initial")) {
  const Limits limits = Limits::read(params);  // numbers: one limit for every element
  lower_ = limits.lower(0, 0);
  upper_ = limits.upper(0, 0);
  if (n_ < 0) throw params.error("N", "is " + number_text(n_) + ": the filter coefficient must be >= 0");
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  if (filter_initial_.size() == 0)
    throw params.error("filter_initial", "is empty", "give a number, or one number per element");
  add_input("e");
  add_output("u");
  declare_state();
  declare_continuous_form();
}

void PID::infer_sizes(SizeContext& sizes) {
  const double T = period();
  if (!continuous_rate() && d_ != 0 && T * n_ > 2)
    throw sizes.error("the derivative filter z_{k+1} = z_k + T N (e_k - z_k) is unstable: T*N = " + number_text(T) +
                          " * " + number_text(n_) + " = " + number_text(T * n_) + " > 2",
                      "lower N to at most " + number_text(2 / T) + ", or run the PID with a smaller step");
  const Size e = sizes.input(0);
  for (auto [name, m] : {std::pair<const char*, const Eigen::MatrixXd*>{"initial", &initial_},
                         {"filter_initial", &filter_initial_}})
    if (m->size() > 1 && Size::of(*m) != e)
      throw sizes.input_error(0, "is " + e.str() + " but '" + std::string(name) + "' is " + Size::of(*m).str(),
                              "give a scalar, which applies to every element, or e's size");
  sizes.set_output(0, e);
  count_ = e.count();
}

void PID::initialize() {
  if (continuous_rate()) {
    x_ = continuous_state().data();
  } else {
    states_.resize(count_, 2);
    x_ = states_.data();
  }
  z_ = x_ + count_;
  const Size s = output_size(0);
  expand_into(x_, initial_, s);
  expand_into(z_, filter_initial_, s);
}

void PID::output(const Step&) {
  double* u = out(0).data();
  const double* e = in(0).data();
  for (int i = 0; i < count_; ++i) u[i] = std::min(std::max(raw(i, e[i]), lower_), upper_);
}

void PID::update(const Step&) {
  if (continuous_rate()) return;  // the solver advances x and z
  const double T = period();
  const double* e = in(0).data();
  for (int i = 0; i < count_; ++i) {
    if (!clamped(i, e[i])) x_[i] += T * e[i];
    z_[i] += T * n_ * (e[i] - z_[i]);
  }
}

void PID::derivatives(const Step&) {
  double* dx = state_derivative().data();
  double* dz = dx + count_;
  const double* e = in(0).data();
  for (int i = 0; i < count_; ++i) {
    dx[i] = clamped(i, e[i]) ? 0.0 : e[i];
    dz[i] = n_ * (e[i] - z_[i]);
  }
}

// docs/diagram-format.md#operating-points: the discrete form's x, then z (the continuous form's
// are continuous states, the engine's).
int PID::discrete_state_size() const { return continuous_rate() ? 0 : 2 * count_; }
void PID::save_state(double* to) const {
  if (!continuous_rate()) std::copy_n(states_.data(), 2 * count_, to);
}
void PID::restore_state(const double* from) {
  if (!continuous_rate()) std::copy_n(from, 2 * count_, states_.data());
}

}  // namespace blockrun::blocks
