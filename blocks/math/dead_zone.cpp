#include "blocks/math/dead_zone.hpp"

namespace blockrun::blocks {

BlockInfo DeadZone::info() {
  return BlockInfo("DeadZone", "math",
                   "A dead zone, element by element: y = 0 for start <= u <= end, y = u - end above it, y = u - "
                   "start below it (start <= end). A NaN input gives NaN.")
      .param(ParamSpec::number("start", -0.5, "the lower edge of the dead zone"))
      .param(ParamSpec::number("end", 0.5, "the upper edge of the dead zone, >= start"))
      .input("in", "u, any size")
      .output("out", "y, the input's size");
}

DeadZone::DeadZone(const Params& params) : Block(params), start_(params.number("start")), end_(params.number("end")) {
  if (start_ > end_)
    throw params.error("start", "is greater than 'end' (" + number_text(start_) + " > " + number_text(end_) + ")",
                       "start and end may have been swapped");
  add_input("in");
  add_output("out");
}

void DeadZone::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void DeadZone::output(const Step&) {
  double* y = out(0).data();
  const double* u = in(0).data();
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) {
    const double x = u[e];
    y[e] = x > end_ ? x - end_ : x < start_ ? x - start_ : x == x ? 0.0 : x;
  }
}

}  // namespace blockrun::blocks
