// String expressions in parameters: "-pi/2", "2*$a1", "-inf" (docs/diagram-format.md#1-a-diagram-file).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace blockrun {

// The `$NAME`s an expression may use. The engine passes the diagram's parameters; a robot file
// passes none.
class ExpressionScope {
 public:
  virtual ~ExpressionScope() = default;
  // The value of $name if the scope has it (throws an Error if it exists but is not a scalar).
  virtual std::optional<double> scalar(const std::string& name) const = 0;
  // Every name the scope has, for "did you mean".
  virtual std::vector<std::string> names() const = 0;
};

// The NAMEs of every $NAME in `text`, in order ("2*$a + $b": a, b).
std::vector<std::string> dollar_names(const std::string& text);

// A scope with no names.
const ExpressionScope& empty_scope();

// Evaluates a scalar expression: numbers, `pi`, `inf`, + - * / ^, parentheses and `$NAME`
// (muparser underneath, so its functions such as sin() and sqrt() work too).
// Refuses (throws Error, with what was probably meant) an unknown `$NAME`, a malformed
// expression, a NaN, a division by zero or an overflow, and an infinity unless `allow_inf`
// (only limits take one).
double evaluate_expression(const std::string& text, const ExpressionScope& scope = empty_scope(),
                           bool allow_inf = false);

}  // namespace blockrun
