#include "blocks/math/saturation.hpp"

#include <limits>
#include <string>

namespace blockrun::blocks {

BlockInfo Saturation::info() {
  return BlockInfo("Saturation", "math",
                   "Holds its input inside [lower, upper] element by element: y = min(max(u, lower), "
                   "upper). Limits are scalars (for every element) or vectors (one per element); "
                   "\"inf\" is allowed and a limit left out is no limit.")
      .param(ParamSpec::vector("lower", nullptr, "the lower limit, a scalar or a vector; left out: none").limit().may_be_absent())
      .param(ParamSpec::vector("upper", nullptr, "the upper limit, a scalar or a vector; left out: none").limit().may_be_absent())
      .input("in", "u")
      .output("out", "u held inside the limits");
}

Saturation::Saturation(const Params& params) : Block(params) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lower_given_ = params.has("lower") ? params.vector("lower") : Eigen::VectorXd::Constant(1, -inf);
  upper_given_ = params.has("upper") ? params.vector("upper") : Eigen::VectorXd::Constant(1, inf);
  for (Eigen::Index i = 0; i < lower_given_.size(); ++i)
    if (lower_given_(i) == inf)
      throw params.error("lower", "is +inf: every output would be +inf", "did you mean \"-inf\" (no lower limit), or leave it out?");
  for (Eigen::Index i = 0; i < upper_given_.size(); ++i)
    if (upper_given_(i) == -inf)
      throw params.error("upper", "is -inf: every output would be -inf", "did you mean \"inf\" (no upper limit), or leave it out?");
  const Eigen::Index nl = lower_given_.size();
  const Eigen::Index nu = upper_given_.size();
  if (nl > 1 && nu > 1 && nl != nu)
    throw params.error("upper", "has " + std::to_string(nu) + " elements but `lower` has " + std::to_string(nl),
                       "vector limits give one value per element of the input; a scalar applies to all");
  const Eigen::Index n = std::max(nl, nu);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = lower_given_(nl == 1 ? 0 : i);
    const double hi = upper_given_(nu == 1 ? 0 : i);
    if (lo > hi)
      throw params.error("lower", (n > 1 ? "element " + std::to_string(i + 1) + ": " : std::string()) + "lower " +
                                      number_text(lo) + " is above upper " + number_text(hi),
                         "lower must be <= upper; were the two swapped?");
  }
  add_input("in", /*feedthrough=*/true);
  add_output("out");
}

void Saturation::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  const int n = static_cast<int>(std::max(lower_given_.size(), upper_given_.size()));
  Size y = u;
  expand_input_ = false;
  if (n > 1) {
    if (u.is_scalar()) {
      y = {n, 1};
      expand_input_ = true;
    } else if (!(u == Size{n, 1})) {
      const char* which = lower_given_.size() > 1 ? "lower" : "upper";
      throw sizes.input_error(0, "is " + u.str() + " (from " + sizes.source_of(0) + ") but `" + which + "` has " +
                                     std::to_string(n) + " elements",
                              "a vector limit needs an input of the same length; a scalar limit applies to any size");
    }
  }
  lower_.resize(y.count());
  upper_.resize(y.count());
  for (int i = 0; i < y.count(); ++i) {
    lower_(i) = lower_given_(lower_given_.size() == 1 ? 0 : i);
    upper_(i) = upper_given_(upper_given_.size() == 1 ? 0 : i);
  }
  sizes.set_output(0, y);
}

void Saturation::output(const Step&) {
  auto y = out(0);
  const auto u = in(0);
  double* yd = y.data();
  const double* ud = u.data();
  const Eigen::Index n = y.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = ud[expand_input_ ? 0 : i];
    yd[i] = x < lower_(i) ? lower_(i) : (x > upper_(i) ? upper_(i) : x);
  }
}

}  // namespace blockrun::blocks
