#include "blocks/sources/ground.hpp"

#include <cmath>

namespace blockrun::blocks {

BlockInfo Ground::info() {
  return BlockInfo("Ground", "sources", "Outputs zeros of a fixed size, e.g. to feed an input that is not used.")
      .param(ParamSpec::vector("size", Json::array({1, 1}), "[rows, cols], whole numbers >= 1"))
      .output("out", "zeros, rows x cols");
}

Ground::Ground(const Params& params) : Block(params) {
  const Eigen::VectorXd s = params.vector("size");
  if (s.size() != 2) throw params.error("size", "has " + std::to_string(s.size()) + " elements", "write [rows, cols], e.g. [3, 1]");
  for (int i = 0; i < 2; ++i)
    if (!(s(i) >= 1) || s(i) != std::floor(s(i)) || s(i) > 1e6)
      throw params.error("size", std::string(i == 0 ? "rows" : "cols") + " is " + number_text(s(i)) +
                                     ": a size is a whole number >= 1",
                         "write [rows, cols], e.g. [3, 1]");
  size_ = {static_cast<int>(s(0)), static_cast<int>(s(1))};
  add_output("out");
}

void Ground::infer_sizes(SizeContext& sizes) { sizes.set_output(0, size_); }

}  // namespace blockrun::blocks
