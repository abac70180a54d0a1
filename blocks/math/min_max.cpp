#include "blocks/math/min_max.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace blockrun::blocks {

BlockInfo MinMax::info() {
  return BlockInfo("MinMax", "math",
                   "The minimum or maximum of its inputs. With one input, over that input's elements into a 1x1 "
                   "output; with several, element by element (a 1x1 input beside larger ones is expanded). A NaN "
                   "among the operands gives NaN.")
      .param(ParamSpec::choice("function", {"min", "max"}, "min", "the minimum or the maximum"))
      .param(ParamSpec::integer("inputs", 1, "the number of inputs, >= 1"))
      .input("in1..inN", "the operands")
      .output("out", "1x1 with one input, else the inputs' size");
}

MinMax::MinMax(const Params& params) : Block(params), max_(params.string("function") == "max") {
  const long n = params.integer("inputs");
  if (n < 1) throw params.error("inputs", "is " + std::to_string(n) + ": a MinMax needs at least one input");
  if (n > 1024) throw params.error("inputs", "is " + std::to_string(n) + ": at most 1024 inputs");
  for (long i = 0; i < n; ++i) add_input("in" + std::to_string(i + 1));
  count_inputs_by({"inputs", ""});
  stride_.assign(n, 1);
  add_output("out");
}

void MinMax::infer_sizes(SizeContext& sizes) {
  if (input_count() == 1) {
    sizes.input(0);
    return sizes.set_output(0, {1, 1});
  }
  const Size y = elementwise_size(sizes, "the operands have one size, or are 1x1");
  for (int i = 0; i < input_count(); ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  sizes.set_output(0, y);
}

namespace {
// The better of a running value and a new operand; NaN wins.
inline double pick(double best, double x, bool max) {
  if (std::isnan(x)) return x;
  return max ? (x > best ? x : best) : (x < best ? x : best);
}
}  // namespace

void MinMax::output(const Step&) {
  double* y = out(0).data();
  const int inputs = input_count();
  if (inputs == 1) {
    const auto u = in(0);
    double best = u.data()[0];
    for (Eigen::Index i = 1; i < u.size() && !std::isnan(best); ++i) best = pick(best, u.data()[i], max_);
    y[0] = best;
    return;
  }
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) {
    double best = in(0).data()[e * stride_[0]];
    for (int i = 1; i < inputs && !std::isnan(best); ++i) best = pick(best, in(i).data()[e * stride_[i]], max_);
    y[e] = best;
  }
}

}  // namespace blockrun::blocks
