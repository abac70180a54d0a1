#include "blocks/sources/sine.hpp"

#include <cmath>

#include "blocks/sources/step.hpp"

namespace blockrun::blocks {

BlockInfo Sine::info() {
  return BlockInfo("Sine", "sources",
                   "A sine wave: y = bias + amplitude*sin(frequency*t + phase), frequency in rad/s. Vector "
                   "parameters give a vector output, element by element; a scalar applies to every element.")
      .param(ParamSpec::vector("amplitude", 1, "the amplitude(s)"))
      .param(ParamSpec::vector("frequency", 1, "the angular frequency (frequencies) in rad/s"))
      .param(ParamSpec::vector("phase", 0, "the phase(s) in radians"))
      .param(ParamSpec::vector("bias", 0, "the offset(s) added"))
      .output("out", "n x 1, n the length of the longest parameter");
}

Sine::Sine(const Params& params) : Block(params) {
  auto v = elementwise_vectors(params, {"amplitude", "frequency", "phase", "bias"});
  amplitude_ = std::move(v[0]);
  frequency_ = std::move(v[1]);
  phase_ = std::move(v[2]);
  bias_ = std::move(v[3]);
  add_output("out");
}

void Sine::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(amplitude_.size()), 1}); }

void Sine::output(const Step& step) {
  auto y = out(0);
  for (Eigen::Index i = 0; i < amplitude_.size(); ++i)
    y(i, 0) = bias_(i) + amplitude_(i) * std::sin(frequency_(i) * step.t + phase_(i));
}

}  // namespace blockrun::blocks
