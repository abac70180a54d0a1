#include "blocks/math/gain.hpp"

#include "blocks/common/elementwise.hpp"

namespace blockrun::blocks {

BlockInfo Gain::info() {
  return BlockInfo("Gain", "math",
                   "Multiplies its input by a gain K: y = K .* u element by element (a scalar on "
                   "either side is expanded), y = K * u (matrix) or y = u * K (matrix_right).")
      .param(ParamSpec::matrix("gain", 1, "the gain K: a scalar, a vector or a matrix"))
      .param(ParamSpec::choice("multiplication", {"elementwise", "matrix", "matrix_right"}, "elementwise",
                               "elementwise: K .* u; matrix: K * u; matrix_right: u * K"))
      .input("in", "u")
      .output("out", "y");
}

Gain::Gain(const Params& params) : Block(params), gain_(params.matrix("gain")) {
  const std::string& m = params.string("multiplication");
  multiplication_ = m == "matrix" ? Multiplication::Matrix
                    : m == "matrix_right" ? Multiplication::MatrixRight
                                          : Multiplication::Elementwise;
  scalar_gain_ = gain_.size() == 1;
  if (scalar_gain_) scalar_ = gain_(0, 0);
  add_input("in", /*feedthrough=*/true);
  add_output("out");
  declare_output_repeatable();
}

// The usual gain, a scalar: y = K u, one multiplication per element, in a function small enough
// to need no stack frame (the matrix gains' code is kept out of it), by the loop for u's count.
// Defined before infer_sizes takes its address: clang instantiates it only where it is defined.
template <int N>
void Gain::scale(Block& block, const Step&) {
  Gain& gain = static_cast<Gain&>(block);
  scale_elements_of<N>(gain.scalar_, gain.in(0).data(), gain.count_, gain.out(0).data());
}

void Gain::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  const Size k = Size::of(gain_);
  count_ = u.count();  // the output's, for a scalar gain
  if (scalar_gain_) scale_ = chosen_for_count(count_, [](auto n) -> StepFunction { return &scale<n>; });
  switch (multiplication_) {
    case Multiplication::Elementwise:
      if (k.is_scalar()) return sizes.set_output(0, u);
      if (u.is_scalar() || u == k) return sizes.set_output(0, k);
      throw sizes.input_error(0, "is " + u.str() + " but the gain is " + k.str(),
                              "element-wise gain needs the same size, or a scalar on one side");
    case Multiplication::Matrix:
      if (k.cols != u.rows && !k.is_scalar())
        throw sizes.input_error(0, "is " + u.str() + " but K * u needs " + std::to_string(k.cols) + " rows (K is " + k.str() + ")");
      return sizes.set_output(0, k.is_scalar() ? u : Size{k.rows, u.cols});
    case Multiplication::MatrixRight:
      if (u.cols != k.rows && !k.is_scalar())
        throw sizes.input_error(0, "is " + u.str() + " but u * K needs " + std::to_string(k.rows) + " columns (K is " + k.str() + ")");
      return sizes.set_output(0, k.is_scalar() ? u : Size{u.rows, k.cols});
  }
}

void Gain::output(const Step& step) {
  if (!scale_) return output_matrix_gain();
  scale_(*this, step);
}

[[gnu::noinline]] void Gain::output_matrix_gain() {
  auto y = out(0);
  const auto u = in(0);
  switch (multiplication_) {
    case Multiplication::Elementwise:
      if (u.size() == 1)
        y = gain_ * u(0, 0);
      else
        y = gain_.cwiseProduct(u);
      break;
    case Multiplication::Matrix: y.noalias() = gain_ * u; break;
    case Multiplication::MatrixRight: y.noalias() = u * gain_; break;
  }
}

}  // namespace blockrun::blocks
