#include "blocks/math/mux.hpp"

#include <string>

namespace blockrun::blocks {

BlockInfo Mux::info() {
  return BlockInfo("Mux", "math",
                   "Stacks its column-vector inputs into one column vector: y = [in1; in2; ...; inN]. "
                   "A matrix input is refused.")
      .param(ParamSpec::integer("inputs", 2, "N, the number of inputs (>= 1)"))
      .input("in1..inN", "column vectors (a 1x1 counts as a vector of one)")
      .output("out", "the inputs stacked in order");
}

Mux::Mux(const Params& params) : Block(params) {
  const long n = params.integer("inputs");
  if (n < 1 || n > 10000)
    throw params.error("inputs", "is " + std::to_string(n) + ": a Mux needs at least one input",
                       "`inputs` is the number of input ports, e.g. 2");
  for (long i = 0; i < n; ++i) add_input("in" + std::to_string(i + 1), /*feedthrough=*/true);
  count_inputs_by({"inputs", ""});
  offsets_.assign(n, 0);
  add_output("out");
  declare_output_repeatable();
}

void Mux::infer_sizes(SizeContext& sizes) {
  int rows = 0;
  for (int i = 0; i < input_count(); ++i) {
    const Size s = sizes.input(i);
    if (s.cols != 1)
      throw sizes.input_error(i, "is " + s.str() + " (from " + sizes.source_of(i) + "): Mux stacks column vectors",
                              s.rows == 1 ? "a row vector: Transpose it first" : "a matrix cannot be stacked by a Mux");
    offsets_[i] = rows;
    rows += s.rows;
  }
  sizes.set_output(0, {rows, 1});
}

void Mux::output(const Step&) {
  auto y = out(0);
  for (int i = 0; i < input_count(); ++i) {
    const auto u = in(i);
    y.block(offsets_[i], 0, u.rows(), 1) = u;
  }
}

}  // namespace blockrun::blocks
