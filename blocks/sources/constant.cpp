#include "blocks/sources/constant.hpp"

namespace blockrun::blocks {

BlockInfo Constant::info() {
  return BlockInfo("Constant", "sources", "Outputs a constant value: y_k = value (a scalar, a vector or a matrix).")
      .param(ParamSpec::matrix("value", nullptr, "the value: a scalar, a vector or a matrix"))
      .output("out", "value, with value's size");
}

Constant::Constant(const Params& params) : Block(params), value_(params.matrix("value")) {
  add_output("out");
  declare_piecewise_constant();
}

void Constant::infer_sizes(SizeContext& sizes) { sizes.set_output(0, Size::of(value_)); }

void Constant::output(const Step&) { out(0) = value_; }

}  // namespace blockrun::blocks
