#include "blocks/math/demux.hpp"

#include <cmath>
#include <string>

namespace blockrun::blocks {

BlockInfo Demux::info() {
  return BlockInfo("Demux", "math",
                   "Splits a column vector into consecutive pieces: `outputs` N (a count: N equal "
                   "pieces, N must divide the input's length) or [w1, ..., wN] (a list of widths that "
                   "add up to the input's length).")
      .param(ParamSpec::vector("outputs", 2, "a count N of equal pieces, or a list of widths [w1, ..., wN]"))
      .input("in", "u, a column vector")
      .output("out1..outN", "consecutive pieces of u");
}

Demux::Demux(const Params& params) : Block(params) {
  const Eigen::VectorXd v = params.vector("outputs");
  by_count_ = v.size() == 1;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double x = v(i);
    if (x != std::floor(x) || x < 1 || x > 1e6) {
      const std::string what = by_count_ ? "the count" : "width " + std::to_string(i + 1);
      throw params.error("outputs", what + " is " + number_text(x) + ": expected a whole number >= 1",
                         by_count_ ? "`outputs` is a count of outputs (2) or a list of widths ([3, 1])"
                                   : "each width is how many elements go to that output");
    }
  }
  const int n = by_count_ ? static_cast<int>(v(0)) : static_cast<int>(v.size());
  if (!by_count_)
    for (Eigen::Index i = 0; i < v.size(); ++i) widths_.push_back(static_cast<int>(v(i)));
  for (int i = 0; i < n; ++i) add_output("out" + std::to_string(i + 1));
  if (by_count_) {
    count_outputs_by({"outputs", ""});
  } else {
    std::vector<std::string> widths;
    for (int w : widths_) widths.push_back(std::to_string(w));
    count_outputs_by({"outputs", "add a width to `outputs`"});
  }
  add_input("in", /*feedthrough=*/true);
}

void Demux::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (u.cols != 1)
    throw sizes.input_error(0, "is " + u.str() + " (from " + sizes.source_of(0) + "): Demux splits a column vector",
                            u.rows == 1 ? "a row vector: Transpose it first" : "");
  const int n = output_count();
  if (by_count_) {
    if (u.rows % n != 0)
      throw sizes.input_error(0, "has " + std::to_string(u.rows) + " elements (from " + sizes.source_of(0) +
                                     "), which do not split into " + std::to_string(n) + " equal outputs",
                              "give `outputs` as a list of widths that add up to " + std::to_string(u.rows));
    widths_.assign(n, u.rows / n);
  } else {
    int total = 0;
    for (int w : widths_) total += w;
    if (total != u.rows)
      throw sizes.input_error(0, "has " + std::to_string(u.rows) + " elements (from " + sizes.source_of(0) +
                                     ") but the widths in `outputs` add up to " + std::to_string(total),
                              "the widths must add up to the input's length");
  }
  offsets_.assign(n, 0);
  int offset = 0;
  for (int i = 0; i < n; ++i) {
    offsets_[i] = offset;
    offset += widths_[i];
    sizes.set_output(i, {widths_[i], 1});
  }
}

void Demux::output(const Step&) {
  const auto u = in(0);
  for (int i = 0; i < output_count(); ++i)
    if (output_used(i)) out(i) = u.block(offsets_[i], 0, widths_[i], 1);
}

}  // namespace blockrun::blocks
