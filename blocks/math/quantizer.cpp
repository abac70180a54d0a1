#include "blocks/math/quantizer.hpp"

#include <cmath>

namespace blockrun::blocks {

BlockInfo Quantizer::info() {
  return BlockInfo("Quantizer", "math",
                   "Rounds its input to a multiple of the interval q, element by element: y = q * round(u / q), "
                   "halves away from zero (q = 0.5: 0.25 -> 0.5, -0.25 -> -0.5).")
      .param(ParamSpec::number("interval", 0.5, "the quantization interval q, > 0"))
      .input("in", "u, any size")
      .output("out", "y, the input's size");
}

Quantizer::Quantizer(const Params& params) : Block(params), q_(params.number("interval")) {
  if (!(q_ > 0))
    throw params.error("interval", "is " + number_text(q_) + ": the interval must be > 0",
                       "a quantizer rounds to multiples of a positive interval, e.g. 0.5");
  add_input("in");
  add_output("out");
}

void Quantizer::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void Quantizer::output(const Step&) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) y[e] = q_ * std::round(u[e] / q_);
}

}  // namespace blockrun::blocks
