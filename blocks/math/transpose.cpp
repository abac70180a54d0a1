#include "blocks/math/transpose.hpp"

namespace blockrun::blocks {

BlockInfo Transpose::info() {
  return BlockInfo("Transpose", "math", "The transpose of its input: y = u^T (r x c in, c x r out).")
      .input("in", "u, any size")
      .output("out", "y = u^T");
}

Transpose::Transpose(const Params& params) : Block(params) {
  add_input("in", /*feedthrough=*/true);
  add_output("out");
}

void Transpose::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  sizes.set_output(0, {u.cols, u.rows});
}

void Transpose::output(const Step&) { out(0) = in(0).transpose(); }

}  // namespace blockrun::blocks
