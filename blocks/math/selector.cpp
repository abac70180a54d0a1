#include "blocks/math/selector.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace blockrun::blocks {

BlockInfo Selector::info() {
  return BlockInfo("Selector", "math",
                   "Picks elements of its input by 1-based index: y = [u(i1); u(i2); ...] (a column "
                   "vector). On a matrix the index counts down the columns (MATLAB's linear index).")
      .param(ParamSpec::vector("indices", nullptr, "the 1-based indices of the elements to output, in order"))
      .input("in", "u")
      .output("out", "the selected elements, a column vector");
}

Selector::Selector(const Params& params) : Block(params) {
  const Eigen::VectorXd v = params.vector("indices");
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double x = v(i);
    if (x != std::floor(x) || x < 1 || x > 2e9) {
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", x);
      throw params.error("indices", "index " + std::to_string(i + 1) + " is " + text + ": expected a whole number >= 1",
                         x == 0 ? "indices are 1-based: the first element is 1" : "indices are 1-based whole numbers");
    }
    indices_.push_back(static_cast<int>(x) - 1);
  }
  add_input("in", /*feedthrough=*/true);
  add_output("out");
}

void Selector::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  for (std::size_t i = 0; i < indices_.size(); ++i)
    if (indices_[i] >= u.count())
      throw sizes.input_error(0, "is " + u.str() + " (from " + sizes.source_of(0) + ") but `indices` asks for element " +
                                     std::to_string(indices_[i] + 1) + ": indices run from 1 to " +
                                     std::to_string(u.count()),
                              "indices are 1-based");
  sizes.set_output(0, {static_cast<int>(indices_.size()), 1});
}

void Selector::output(const Step&) {
  auto y = out(0);
  const double* u = in(0).data();
  for (std::size_t i = 0; i < indices_.size(); ++i) y(static_cast<Eigen::Index>(i), 0) = u[indices_[i]];
}

}  // namespace blockrun::blocks
