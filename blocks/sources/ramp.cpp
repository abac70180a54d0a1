#include "blocks/sources/ramp.hpp"

#include "blocks/sources/step.hpp"

namespace blockrun::blocks {

BlockInfo Ramp::info() {
  return BlockInfo("Ramp", "sources",
                   "A ramp: y = initial while t < start, then y = initial + slope*(t - start). Vector "
                   "parameters give a vector output, element by element; a scalar applies to every element.")
      .param(ParamSpec::vector("slope", 1, "the slope(s), per second"))
      .param(ParamSpec::vector("start", 0, "the time(s) the ramp starts, in seconds"))
      .param(ParamSpec::vector("initial", 0, "the value(s) before the start"))
      .output("out", "n x 1, n the length of the longest parameter");
}

Ramp::Ramp(const Params& params) : Block(params) {
  auto v = elementwise_vectors(params, {"slope", "start", "initial"});
  slope_ = std::move(v[0]);
  start_ = std::move(v[1]);
  initial_ = std::move(v[2]);
  add_output("out");
}

void Ramp::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(slope_.size()), 1}); }

void Ramp::output(const Step& step) {
  auto y = out(0);
  for (Eigen::Index i = 0; i < slope_.size(); ++i)
    y(i, 0) = step.t < start_(i) ? initial_(i) : initial_(i) + slope_(i) * (step.t - start_(i));
}

}  // namespace blockrun::blocks
