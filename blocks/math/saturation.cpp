#include "blocks/math/saturation.hpp"

#include <string>

#include "blocks/common/limits.hpp"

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
  const Limits limits = Limits::read(params);  // vectors (a scalar is a 1-vector)
  lower_given_ = limits.lower.reshaped();
  upper_given_ = limits.upper.reshaped();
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
