#include "engine/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <deque>
#include <limits>
#include <regex>

#include "engine/error.hpp"

namespace blockrun {

namespace {

class EmptyScope final : public ExpressionScope {
 public:
  std::optional<double> scalar(const std::string&) const override { return std::nullopt; }
  std::vector<std::string> names() const override { return {}; }
};

bool mentions_inf(const std::string& text) {
  static const std::regex inf_token(R"((^|[^A-Za-z0-9_$])inf($|[^A-Za-z0-9_]))");
  return std::regex_search(text, inf_token);
}

}  // namespace

const ExpressionScope& empty_scope() {
  static const EmptyScope scope;
  return scope;
}

double evaluate_expression(const std::string& text, const ExpressionScope& scope, bool allow_inf) {
  mu::Parser parser;
  parser.DefineNameChars("0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ$");
  parser.DefineConst("pi", 3.14159265358979323846);
  parser.DefineConst("inf", std::numeric_limits<double>::infinity());

  // Every $NAME must be a scalar parameter of the scope; unknown names are refused with a hint.
  static const std::regex dollar_name(R"(\$([A-Za-z_][A-Za-z0-9_]*))");
  std::deque<double> values;  // stable addresses for muparser's variables
  for (std::sregex_iterator it(text.begin(), text.end(), dollar_name), end; it != end; ++it) {
    const std::string name = (*it)[1].str();
    const std::optional<double> value = scope.scalar(name);
    if (!value) {
      std::vector<std::string> known = scope.names();
      throw Error("unknown parameter '$" + name + "' in expression \"" + text + "\"", {},
                  known.empty() ? "this diagram declares no parameters"
                                : did_you_mean(name, known));
    }
    values.push_back(*value);
    parser.DefineVar("$" + name, &values.back());
  }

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
