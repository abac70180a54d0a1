#include "blocks/lookup/lookup_1d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace blockrun::blocks {

BlockInfo Lookup1D::info() {
  return BlockInfo("Lookup1D", "lookup",
                   "A one-dimensional lookup table, element by element on its input. With b_i <= u < b_{i+1}: "
                   "linear gives t_i + (u - b_i)/(b_{i+1} - b_i)*(t_{i+1} - t_i) (u on a breakpoint gives its "
                   "value exactly); nearest gives the value at the nearer breakpoint (a tie takes the higher "
                   "one); flat gives t_i, the value at the last breakpoint <= u. Outside the breakpoints, clip "
                   "holds the end values; linear (with linear interpolation only) extends the end segments. A "
                   "NaN input gives NaN.")
      .param(ParamSpec::vector("breakpoints", nullptr, "b_1 < b_2 < ... < b_n, strictly increasing, n >= 2").required())
      .param(ParamSpec::vector("table", nullptr, "t_1..t_n, the output at each breakpoint").required())
      .param(ParamSpec::choice("interpolation", {"linear", "nearest", "flat"}, "linear", "between breakpoints"))
      .param(ParamSpec::choice("extrapolation", {"clip", "linear"}, "clip",
                               "outside the breakpoints: hold the end values, or extend the end segments"))
      .input("in", "u, any size")
      .output("out", "f(u), the input's size");
}

void check_breakpoints(const Params& params, const char* name, const Eigen::VectorXd& b) {
  if (b.size() < 2)
    throw params.error(name, "has " + std::to_string(b.size()) + " element" + (b.size() == 1 ? "" : "s") +
                                 ": a table needs at least 2 breakpoints",
                       "a constant output is a Constant block");
  for (Eigen::Index i = 0; i < b.size(); ++i)
    if (!std::isfinite(b(i))) throw params.error(name, "has an infinite element " + std::to_string(i + 1));
  for (Eigen::Index i = 1; i < b.size(); ++i)
    if (!(b(i) > b(i - 1)))
      throw params.error(name,
                         "is not strictly increasing: element " + std::to_string(i + 1) + " (" + number_text(b(i)) +
                             ") is not greater than element " + std::to_string(i) + " (" + number_text(b(i - 1)) + ")",
                         "list the breakpoints in increasing order, each once, with the table in the same order");
}

Eigen::Index segment_of(const double* b, Eigen::Index n, double u) {
  // The last i with b_i <= u, kept inside 0..n-2 so that u = b_n falls in the last segment.
  const double* it = std::upper_bound(b, b + n, u);
  const Eigen::Index i = (it - b) - 1;
  return std::clamp<Eigen::Index>(i, 0, n - 2);
}

Lookup1D::Lookup1D(const Params& params)
    : Block(params), breakpoints_(params.vector("breakpoints")), table_(params.vector("table")) {
  check_breakpoints(params, "breakpoints", breakpoints_);
  if (table_.size() != breakpoints_.size())
    throw params.error("table",
                       "has " + std::to_string(table_.size()) + " elements but 'breakpoints' has " +
                           std::to_string(breakpoints_.size()),
                       "give one table value per breakpoint");
  const std::string& i = params.string("interpolation");
  interpolation_ = i == "nearest" ? Interpolation::Nearest : i == "flat" ? Interpolation::Flat : Interpolation::Linear;
  extrapolate_ = params.string("extrapolation") == "linear";
  if (extrapolate_ && interpolation_ != Interpolation::Linear)
    throw params.error("extrapolation", "\"linear\" needs linear interpolation, not \"" + i + "\"",
                       "use \"clip\" with nearest or flat interpolation");
  add_input("in");
  add_output("out");
}

void Lookup1D::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

double Lookup1D::lookup(const double* b, const double* t, Eigen::Index n, double u, Interpolation interpolation,
                        bool extrapolate) {
  if (std::isnan(u)) return std::numeric_limits<double>::quiet_NaN();
  if (!extrapolate) {
    if (u <= b[0]) return t[0];
    if (u >= b[n - 1]) return t[n - 1];
  }
  const Eigen::Index i = segment_of(b, n, u);
  switch (interpolation) {
    case Interpolation::Linear:
      if (u == b[i]) return t[i];
      if (u == b[i + 1]) return t[i + 1];
      return t[i] + (u - b[i]) / (b[i + 1] - b[i]) * (t[i + 1] - t[i]);
    case Interpolation::Nearest: return u - b[i] < b[i + 1] - u ? t[i] : t[i + 1];
    case Interpolation::Flat: return u >= b[i + 1] ? t[i + 1] : t[i];
  }
  return t[i];
}

void Lookup1D::output(const Step&) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index count = output_size(0).count();
  const Eigen::Index n = breakpoints_.size();
  for (Eigen::Index e = 0; e < count; ++e)
    y[e] = lookup(breakpoints_.data(), table_.data(), n, u[e], interpolation_, extrapolate_);
}

}  // namespace blockrun::blocks
