#include "blocks/math/math_function.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

namespace {
const std::vector<std::string>& function_names() {
  static const std::vector<std::string> names = {"abs", "sqrt", "exp", "log", "sin", "cos", "tan", "square", "reciprocal"};
  return names;
}
}  // namespace

BlockInfo MathFunction::info() {
  return BlockInfo("MathFunction", "math",
                   "Applies a function to every element: abs, sqrt, exp (the default, as in "
                   "Simulink), log (natural), sin, cos, tan (radians), square (u^2) or reciprocal "
                   "(1/u). Outside a function's domain the result is IEEE's nan or inf "
                   "(sqrt(-1) = nan, log(0) = -inf, 1/0 = inf), not an error. Under zero crossing (ode45, "
                   "cvode) abs watches u element by element and keeps the sign of u between events; the "
                   "other functions watch nothing.")
      .param(ParamSpec::choice("function", function_names(), "exp", "the function applied to each element"))
      .input("in", "u, any size")
      .output("out", "f(u), element by element");
}

MathFunction::MathFunction(const Params& params) : Block(params) {
  const std::string& f = params.string("function");
  const auto& names = function_names();
  int index = 0;
  while (index < static_cast<int>(names.size()) && names[index] != f) ++index;
  if (index == static_cast<int>(names.size()))  // the Choice kind already refuses this
    throw params.error("function", "'" + f + "' is not a function of MathFunction", did_you_mean(f, names));
  function_ = static_cast<Function>(index);
  add_input("in", /*feedthrough=*/true);
  add_output("out");
}

void MathFunction::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (locating_events() && function_ == Function::Abs) {
    negative_.assign(u.count(), 0);
    zero_side_.assign(u.count(), 0);
  }
  sizes.set_output(0, u);
}

namespace {
template <class F>
void apply(const double* u, double* y, Eigen::Index n, F f) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = f(u[i]);
}
}  // namespace

void MathFunction::output(const Step& step) {
  auto y = out(0);
  const auto u = in(0);
  const double* ud = u.data();
  double* yd = y.data();
  const Eigen::Index n = y.size();
  if (step.keep_modes && !negative_.empty()) {  // abs inside an integration: by the kept sign (docs/diagram-format.md#events)
    for (Eigen::Index i = 0; i < n; ++i) yd[i] = negative_[i] ? -ud[i] : ud[i];
    return;
  }
  switch (function_) {
    case Function::Abs: apply(ud, yd, n, [](double x) { return std::abs(x); }); break;
    case Function::Sqrt: apply(ud, yd, n, [](double x) { return std::sqrt(x); }); break;
    case Function::Exp: apply(ud, yd, n, [](double x) { return std::exp(x); }); break;
    case Function::Log: apply(ud, yd, n, [](double x) { return std::log(x); }); break;
    case Function::Sin: apply(ud, yd, n, [](double x) { return std::sin(x); }); break;
    case Function::Cos: apply(ud, yd, n, [](double x) { return std::cos(x); }); break;
    case Function::Tan: apply(ud, yd, n, [](double x) { return std::tan(x); }); break;
    case Function::Square: apply(ud, yd, n, [](double x) { return x * x; }); break;
    case Function::Reciprocal: apply(ud, yd, n, [](double x) { return 1.0 / x; }); break;
  }
}

void MathFunction::zero_crossings(const Step&, double* g) const {
  const double* u = in(0).data();
  for (std::size_t i = 0; i < negative_.size(); ++i) g[i] = past_zero(u[i], zero_side_[i]);
}

std::string MathFunction::zero_crossing_name(int i) const {
  return element_name("u", i, static_cast<long>(negative_.size()));
}

bool MathFunction::refresh_modes(const Step& step) {
  const double* u = in(0).data();
  bool changed = false;
  for (std::size_t i = 0; i < negative_.size(); ++i) {
    // At a located event a u met exactly at 0 is crossing it: the sign past it.
    const bool on_it = step.at_event && u[i] == 0;
    const char now = on_it ? !negative_[i] : u[i] < 0 ? 1 : 0;
    zero_side_[i] = on_it ? (now ? -1 : 1) : 0;
    changed = changed || now != negative_[i];
    negative_[i] = now;
  }
  return changed;
}

}  // namespace blockrun::blocks
