#include "blocks/continuous/integrator.hpp"

#include "blocks/common/limits.hpp"
#include "blocks/common/state_size.hpp"

namespace blockrun::blocks {

BlockInfo Integrator::info() {
  return BlockInfo("Integrator", "continuous",
                   "Integrates its input in continuous time: x' = u, y = x, x(t_start) = initial, advanced by "
                   "the diagram's solver. Not direct feedthrough: it breaks algebraic loops. With lower/upper "
                   "limits x_0 must lie inside them, a component sitting on a limit with u pushing outwards has "
                   "x' = 0, and after each step of the solver the state is clamped into the limits. A non-scalar "
                   "initial sets the output's size; a scalar one is expanded to the input's.")
      .param(ParamSpec::matrix("initial", 0, "the initial state x_0; its size sets the output's (a scalar is "
                                             "expanded to the input's size)"))
      .param(Limits::lower_spec("the state"))
      .param(Limits::upper_spec("the state"))
      .input("in", "u = x': the rate, the output's size (not direct feedthrough)")
      .output("out", "y = x: the integral");
}

Integrator::Integrator(const Params& params) : Block(params), initial_(params.matrix("initial")) {
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give a number, or one number per element");
  const Limits limits = Limits::read(params);
  limited_ = limits.given;
  lower_ = limits.lower;
  upper_ = limits.upper;
  common_size(params, {{"initial", &initial_}, {"lower", &lower_}, {"upper", &upper_}});
  const Size size = Size::of(initial_);
  const Eigen::MatrixXd lo = expanded(lower_, size), hi = expanded(upper_, size);
  if (limited_ && (lower_.size() == 1 || lower_.size() == initial_.size()) &&
      (upper_.size() == 1 || upper_.size() == initial_.size()))
    for (Eigen::Index i = 0; i < initial_.size(); ++i)
      if (initial_(i) < lo(i) || initial_(i) > hi(i))
        throw params.error("initial",
                           (initial_.size() > 1 ? "element " + std::to_string(i + 1) + " " : std::string()) + "is " +
                               number_text(initial_(i)) + ", outside the limits [" + number_text(lo(i)) + ", " +
                               number_text(hi(i)) + "]",
                           "start the integrator inside its limits");
  add_input("in", /*feedthrough=*/false);
  add_output("out");
  declare_continuous_state();
}

void Integrator::infer_sizes(SizeContext& sizes) { infer_state_size(sizes, initial_, {&lower_, &upper_}); }

void Integrator::initialize() {
  const Size size = output_size(0);
  auto x = continuous_state();
  expand_into(x.data(), initial_, size);
  lo_.resize(size.count());
  hi_.resize(size.count());
  expand_into(lo_.data(), lower_, size);
  expand_into(hi_.data(), upper_, size);
  out(0).reshaped() = x;
}

void Integrator::output(const Step&) { out(0).reshaped() = continuous_state(); }

void Integrator::derivatives(const Step&) {
  auto dx = state_derivative();
  dx = in(0).reshaped();
  if (!limited_) return;
  const auto x = continuous_state();
  for (Eigen::Index i = 0; i < dx.size(); ++i)
    if ((x(i) <= lo_(i) && dx(i) < 0) || (x(i) >= hi_(i) && dx(i) > 0)) dx(i) = 0;
}

bool Integrator::project_state() {
  if (!limited_) return false;
  auto x = continuous_state();
  bool moved = false;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double clamped = std::min(std::max(x(i), lo_(i)), hi_(i));
    moved = moved || clamped != x(i);
    x(i) = clamped;
  }
  return moved;
}

}  // namespace blockrun::blocks
