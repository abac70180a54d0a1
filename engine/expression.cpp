#include "engine/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <deque>
#include <limits>
#include <mutex>

#include "engine/error.hpp"
#include "engine/names.hpp"

namespace blockrun {

namespace {

class EmptyScope final : public ExpressionScope {
 public:
  std::optional<double> scalar(const std::string&) const override { return std::nullopt; }
  std::vector<std::string> names() const override { return {}; }
};

// The texts below are scanned by hand, in one pass: libstdc++'s std::regex recurses once per
// character matched, so a long expression would overflow the stack.

// Whether `inf` appears as a word of its own (not inside a name such as $inflow).
bool mentions_inf(const std::string& text) {
  for (std::size_t at = text.find("inf"); at != std::string::npos; at = text.find("inf", at + 1)) {
    const bool starts = at == 0 || !(is_name_char(text[at - 1]) || text[at - 1] == '$');
    const bool ends = at + 3 == text.size() || !is_name_char(text[at + 3]);
    if (starts && ends) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> dollar_names(const std::string& text) {
  std::vector<std::string> names;
  for (std::size_t at = text.find('$'); at != std::string::npos; at = text.find('$', at + 1)) {
    if (at + 1 >= text.size() || !is_name_start(text[at + 1])) continue;
    std::size_t end = at + 2;
    while (end < text.size() && is_name_char(text[end])) ++end;
    names.push_back(text.substr(at + 1, end - at - 1));
    at = end - 1;
  }
  return names;
}

const ExpressionScope& empty_scope() {
  static const EmptyScope scope;
  return scope;
}

double evaluate_expression(const std::string& text, const ExpressionScope& scope, bool allow_inf) {
  // muparser's error messages are a table the library fills as it makes its errors, shared by
  // every parser and not guarded: two threads compiling at once (a sweep's) race on it
  // (ThreadSanitizer saw it). Expressions are evaluated before the first step only, so one at
  // a time costs a sweep nothing worth measuring.
  // Every $NAME must be a scalar parameter of the scope; unknown names are refused with a hint.
  // Their values first, before the lock: a parameter that is itself an expression ("2*$K") is
  // evaluated here, by this function.
  const std::vector<std::string> names = dollar_names(text);
  std::deque<double> values;  // stable addresses for muparser's variables
  for (const std::string& name : names) {
    const std::optional<double> value = scope.scalar(name);
    if (!value) {
      std::vector<std::string> known = scope.names();
      throw Error("unknown parameter '$" + name + "' in expression \"" + text + "\"", {},
                  known.empty() ? "this diagram declares no parameters"
                                : did_you_mean(name, known));
    }
    values.push_back(*value);
  }

  static std::mutex muparser;
  const std::lock_guard<std::mutex> one_at_a_time(muparser);
  mu::Parser parser;
  parser.DefineNameChars("0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ$");
  parser.DefineConst("pi", 3.14159265358979323846);
  parser.DefineConst("inf", std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < names.size(); ++i) parser.DefineVar("$" + names[i], &values[i]);

  double result = 0;
  try {
    parser.SetExpr(text);
    result = parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw Error("bad expression \"" + text + "\": " + e.GetMsg(), {},
                "an expression uses numbers, pi, inf, + - * / ^, parentheses and $NAME");
  }
  if (std::isnan(result)) throw Error("expression \"" + text + "\" is not a number (NaN)");
  if (std::isinf(result)) {
    if (!mentions_inf(text)) throw Error("expression \"" + text + "\" divides by zero or overflows");
    if (!allow_inf)
      throw Error("expression \"" + text + "\" is infinite", {},
                  "infinity is accepted only where a limit is meant");
  }
  return result;
}

}  // namespace blockrun
