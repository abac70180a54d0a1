#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace mu {
class Parser;
}

namespace blockrun::blocks {

// Fcn (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y = f(u1..un, t) from `expression` (1x1 out) or `expressions` (one
// row each). The language: numbers, pi, inf, + - * / ^, parentheses, `$NAME` parameters, the
// input's elements u1..un (column-major; MATLAB's u(1) is refused with that hint), t,
// comparisons < <= > >= == != (1 or 0; MATLAB's ~= is !=), and the
// functions abs sqrt exp log sin cos tan asin acos atan atan2 sinh cosh tanh min max sign floor
// ceil round (log natural, round halves away from zero, min/max of two values).
// Each expression is checked at load (syntax, unknown names and functions, with the position),
// its highest u_i against the input's size when sizes are worked out, and parsed into muparser's
// bytecode in `initialize`, with u1..un bound to the input buffer's elements and t to a member:
// a step copies nothing and allocates nothing. A non-finite result stops the run (exit 1).
class Fcn final : public Block {
 public:
  static BlockInfo info();
  explicit Fcn(const Params& params);
  ~Fcn() override;

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;

  // The functions the language has, in the format's order.
  static const std::vector<std::string>& function_names();

 private:
  // Makes a parser for `text` with the language's functions and constants, the `$NAME`s and t.
  std::unique_ptr<mu::Parser> make_parser(const std::string& text);

  std::vector<std::string> texts_;
  std::vector<std::unique_ptr<mu::Parser>> parsers_;
  std::vector<std::pair<std::string, double>> constants_;  // "$NAME" -> value
  long highest_u_ = 0;       // the largest i of any u_i used
  std::string highest_text_;  // the expression that uses it, for the size refusal
  double t_ = 0;              // bound to the parsers' `t`
};

}  // namespace blockrun::blocks
