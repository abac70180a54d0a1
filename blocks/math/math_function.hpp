#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// MathFunction (in -> out), docs/diagram-format.md#42-math: y_i = f(u_i) element by element, any size, with
// `function` f one of (default exp, as Simulink's Math Function block):
//   abs: |u|   sqrt: sqrt(u)   exp: e^u   log: ln(u)   sin, cos, tan (radians)
//   square: u*u   reciprocal: 1/u
// Each is the C library's function (std::sqrt, std::exp, ...), so results are those of IEEE
// arithmetic: outside a function's domain the output is nan or inf, not an error
// (sqrt(-1) = nan, log(0) = -inf, log(-1) = nan, reciprocal(0) = inf). Direct feedthrough.
// Under zero crossing (docs/diagram-format.md#events) `abs` watches u element by element and keeps
// the sign of u as each element's mode: inside an integration y = u or -u by that sign.
class MathFunction final : public Block {
 public:
  static BlockInfo info();
  explicit MathFunction(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return static_cast<int>(negative_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  enum class Function { Abs, Sqrt, Exp, Log, Sin, Cos, Tan, Square, Reciprocal };
  Function function_;
  std::vector<char> negative_;  // abs under zero crossing: u < 0, per element, as the last major time left it
  std::vector<signed char> zero_side_;  // per element: past_zero's side (blocks/common/zero_crossings.hpp)
};

}  // namespace blockrun::blocks
