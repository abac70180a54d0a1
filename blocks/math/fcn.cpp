#include "blocks/math/fcn.hpp"

#include <muParser.h>

#include "engine/compile/resolve.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace blockrun::blocks {

namespace {
double f_abs(double x) { return std::abs(x); }
double f_sqrt(double x) { return std::sqrt(x); }
double f_exp(double x) { return std::exp(x); }
double f_log(double x) { return std::log(x); }
double f_sin(double x) { return std::sin(x); }
double f_cos(double x) { return std::cos(x); }
double f_tan(double x) { return std::tan(x); }
double f_asin(double x) { return std::asin(x); }
double f_acos(double x) { return std::acos(x); }
double f_atan(double x) { return std::atan(x); }
double f_atan2(double y, double x) { return std::atan2(y, x); }
double f_sinh(double x) { return std::sinh(x); }
double f_cosh(double x) { return std::cosh(x); }
double f_tanh(double x) { return std::tanh(x); }
double f_min(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : a < b ? a : b; }
double f_max(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : a > b ? a : b; }
double f_sign(double x) { return x > 0 ? 1.0 : x < 0 ? -1.0 : x; }  // sign(0) = 0, sign(NaN) = NaN
double f_floor(double x) { return std::floor(x); }
double f_ceil(double x) { return std::ceil(x); }
double f_round(double x) { return std::round(x); }  // halves away from zero, as MATLAB's round

const char* const kNameChars = "0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ$";

struct Name {
  std::string text;
  std::size_t position;  // 0-based
  bool call;             // followed by '('
};

// The identifiers of an expression, numbers (1e-5, 2.5E3) skipped.
std::vector<Name> names_in(const std::string& s) {
  std::vector<Name> names;
  std::size_t i = 0;
  auto is_name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '$'; };
  while (i < s.size()) {
    const char c = s[i];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.')) ++i;
      if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
        if (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) {
          i = j;
          while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
        }
      }
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '$') {
      const std::size_t start = i;
      while (i < s.size() && is_name_char(s[i])) ++i;
      std::size_t j = i;
      while (j < s.size() && s[j] == ' ') ++j;
      names.push_back({s.substr(start, i - start), start, j < s.size() && s[j] == '('});
      continue;
    }
    ++i;
  }
  return names;
}

// MATLAB's `u(i)` as the language writes it: "u(1)" -> "u1" ("" unless the parentheses hold a
// whole number >= 1). `open` is the position of the '('.
std::string matlab_index(const std::string& s, std::size_t open) {
  const std::size_t close = s.find(')', open);
  if (close == std::string::npos) return {};
  const std::string inside = trim(s.substr(open + 1, close - open - 1));
  if (inside.empty() || inside.size() > 9 || inside[0] == '0' ||
      inside.find_first_not_of("0123456789") != std::string::npos)
    return {};
  return "u" + inside;
}

// The text muparser parses: MATLAB's `~=` is written `!=` there (same length, so the positions
// of muparser's messages stay those of the expression as written).
std::string parser_text(std::string text) {
  for (std::size_t at = text.find("~="); at != std::string::npos; at = text.find("~=", at + 2)) text[at] = '!';
  return text;
}

// "u<i>", built by appending (GCC 12 warns falsely, -Wstringop-overflow, on "u" + std::to_string(i)).
std::string u_name(long i) {
  std::string name = "u";
  name += std::to_string(i);
  return name;
}

// i for "u<i>" (i >= 1 without leading zeros), else 0.
long u_index(const std::string& name) {
  if (name.size() < 2 || name[0] != 'u' || name[1] == '0') return 0;
  long i = 0;
  for (std::size_t k = 1; k < name.size(); ++k) {
    if (!std::isdigit(static_cast<unsigned char>(name[k]))) return 0;
    if (i > 100000000) return -1;  // absurdly large
    i = i * 10 + (name[k] - '0');
  }
  return i;
}
}  // namespace

const std::vector<std::string>& Fcn::function_names() {
  static const std::vector<std::string> names = {"abs",  "sqrt", "exp",  "log", "sin", "cos",  "tan",
                                                 "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                                 "min",  "max",  "sign", "floor", "ceil", "round"};
  return names;
}

BlockInfo Fcn::info() {
  return BlockInfo("Fcn", "math",
                   "Evaluates an expression of its input's elements u1..un (column-major) and the time t: "
                   "`expression` gives a 1x1 output, `expressions` (a list) a column vector, one row each. The "
                   "language: numbers, pi, inf, + - * / ^, parentheses, $NAME parameters, comparisons < <= > >= "
                   "== != (1 or 0; ~= is != as in MATLAB), and abs, sqrt, exp, log (natural), sin, cos, tan, asin, "
                   "acos, atan, atan2(y, x), sinh, cosh, tanh, min(a, b), max(a, b), sign, floor, ceil, round "
                   "(halves away from zero). MATLAB's u(1) is written u1. Unknown names and syntax errors are "
                   "refused at load with their position; a u_i beyond the input's elements when sizes are worked "
                   "out. A result that is not finite stops the run.")
      .param(ParamSpec::string("expression", nullptr, "the expression, e.g. \"u1*sin(t) + $K*u2\" (or give "
                                                      "`expressions`)")
                 .may_be_absent())
      .param(ParamSpec::strings("expressions", nullptr, "a list of expressions, one output row each (or give "
                                                        "`expression`)")
                 .may_be_absent())
      .input("in", "u, any size: its elements are u1..un, column-major")
      .output("out", "1x1 for `expression`, k x 1 for k `expressions`");
}

Fcn::~Fcn() = default;

std::unique_ptr<mu::Parser> Fcn::make_parser(const std::string& text) {
  auto p = std::make_unique<mu::Parser>();
  p->DefineNameChars(kNameChars);
  p->ClearFun();
  p->ClearConst();
  p->DefineConst("pi", 3.14159265358979323846);
  p->DefineConst("inf", std::numeric_limits<double>::infinity());
  for (const auto& [name, value] : constants_) p->DefineConst(name, value);
  p->DefineFun("abs", f_abs);
  p->DefineFun("sqrt", f_sqrt);
  p->DefineFun("exp", f_exp);
  p->DefineFun("log", f_log);
  p->DefineFun("sin", f_sin);
  p->DefineFun("cos", f_cos);
  p->DefineFun("tan", f_tan);
  p->DefineFun("asin", f_asin);
  p->DefineFun("acos", f_acos);
  p->DefineFun("atan", f_atan);
  p->DefineFun("atan2", f_atan2);
  p->DefineFun("sinh", f_sinh);
  p->DefineFun("cosh", f_cosh);
  p->DefineFun("tanh", f_tanh);
  p->DefineFun("min", f_min);
  p->DefineFun("max", f_max);
  p->DefineFun("sign", f_sign);
  p->DefineFun("floor", f_floor);
  p->DefineFun("ceil", f_ceil);
  p->DefineFun("round", f_round);
  p->DefineVar("t", &t_);
  p->SetExpr(text);
  return p;
}

Fcn::Fcn(const Params& params) : Block(params) {
  const bool one = params.given("expression"), many = params.given("expressions");
  if (one == many)
    throw params.block_error(one ? "gives both 'expression' and 'expressions'" : "needs 'expression' or 'expressions'",
                             "one expression (a 1x1 output): \"expression\": \"u1*u2\"; several (a column "
                             "vector): \"expressions\": [\"u1\", \"2*u2\"]");
  const char* param = one ? "expression" : "expressions";
  texts_ = one ? std::vector<std::string>{params.string("expression")} : params.strings("expressions");
  if (texts_.empty()) throw params.error(param, "is an empty list", "give at least one expression");
  // The `$NAME`s the expressions use, with their values (the engine resolved them in the diagram's
  // scope: a name absent there is unknown, or not a scalar).
  std::vector<std::string> scope_names;
  if (params.has(kExpressionScope)) {
    const Json& scope = params.json(kExpressionScope);
    for (const auto& [name, value] : scope.at("values").items()) constants_.emplace_back("$" + name, value.get<double>());
    for (const auto& name : scope.at("names")) scope_names.push_back(name.get<std::string>());
  }

  std::vector<std::string> variables = {"t", "pi", "inf"};
  for (const auto& c : constants_) variables.push_back(c.first);
  for (std::size_t k = 0; k < texts_.size(); ++k) {
    const std::string& text = texts_[k];
    const std::string which = many ? " (element " + std::to_string(k + 1) + ")" : "";
    auto refuse = [&](std::size_t pos, const std::string& what, const std::string& hint) {
      return params.error(param, what + " at position " + std::to_string(pos + 1) + " of \"" + text + "\"" + which, hint);
    };
    if (text.find_first_not_of(" \t") == std::string::npos)
      throw params.error(param, "is empty" + which, "write an expression, e.g. \"2*u1\"");
    // Names first: an unknown function or variable is named, with what was probably meant.
    long used = 0;
    for (const Name& n : names_in(text)) {
      const auto& functions = function_names();
      const bool is_function = std::find(functions.begin(), functions.end(), n.text) != functions.end();
      if (n.call) {
        if (n.text == "u") {
          // MATLAB's indexing: the language names the elements u1..un.
          const std::string element = matlab_index(text, text.find('(', n.position));
          const std::string written = element.empty() ? "u(...)" : "u(" + element.substr(1) + ")";
          throw refuse(n.position, "'" + written + "' is MATLAB's indexing; here the input's elements are u1..un",
                       element.empty() ? "write u1, u2, ... for MATLAB's u(1), u(2), ..."
                                       : "write " + element + " for MATLAB's " + written);
        }
        if (!is_function) throw refuse(n.position, "unknown function '" + n.text + "'", did_you_mean(n.text, functions));
        continue;
      }
      if (is_function)
        throw refuse(n.position, "function '" + n.text + "' without its arguments", "write " + n.text + "(...)");
      if (n.text[0] == '$') {
        if (std::find(variables.begin(), variables.end(), n.text) != variables.end()) continue;
        const std::string bare = n.text.substr(1);
        const bool known = std::find(scope_names.begin(), scope_names.end(), bare) != scope_names.end();
        throw refuse(n.position,
                     known ? "parameter '" + n.text + "' is not a scalar" : "unknown parameter '" + n.text + "'",
                     known            ? "an expression's $NAME is a number"
                     : scope_names.empty() ? "this diagram declares no parameters"
                                           : did_you_mean(bare, scope_names));
      }
      if (std::find(variables.begin(), variables.end(), n.text) != variables.end()) continue;
      const long i = u_index(n.text);
      if (i < 0) throw refuse(n.position, "'" + n.text + "' is out of range", "the input's elements are u1..un");
      if (i == 0) {
        std::vector<std::string> candidates = variables;
        candidates.insert(candidates.end(), {"u1", "u2", "u3"});
        candidates.insert(candidates.end(), functions.begin(), functions.end());
        std::string hint = did_you_mean(n.text, candidates);
        if (n.text == "u") hint = "the input's elements are u1..un: a scalar input is u1";
        throw refuse(n.position, "unknown variable '" + n.text + "'",
                     hint + (hint.empty() ? "" : "; ") + "the names are u1..un (the input's elements), t, pi, inf "
                                                          "and $NAME parameters");
      }
      used = std::max(used, i);
    }
    if (used > highest_u_) highest_u_ = used, highest_text_ = text;
    // Then the syntax, by parsing with every u_i bound to a dummy.
    std::vector<double> dummies(static_cast<std::size_t>(used) + 1, 1.0);
    auto parser = make_parser(parser_text(text));
    try {
      for (long i = 1; i <= used; ++i) parser->DefineVar(u_name(i), &dummies[i]);
      parser->Eval();
    } catch (const mu::Parser::exception_type& e) {
      const int pos = std::max(0, e.GetPos());
      throw refuse(static_cast<std::size_t>(pos), "syntax error (" + e.GetMsg() + ")",
                   "an expression uses numbers, u1..un, t, $NAME, + - * / ^, comparisons, parentheses and the "
                   "functions " + join(function_names()));
    }
    parsers_.push_back(std::move(parser));
  }
  add_input("in");
  add_output("out");
}

void Fcn::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  if (highest_u_ > u.count())
    throw sizes.input_error(0,
                            "has " + std::to_string(u.count()) + " element" + (u.count() == 1 ? "" : "s") +
                                " but the expression \"" + highest_text_ + "\" uses u" + std::to_string(highest_u_),
                            "the input's elements are u1..u" + std::to_string(u.count()) +
                                " (column-major); feed a larger signal (a Mux) or fix the expression");
  sizes.set_output(0, {static_cast<int>(parsers_.size()), 1});
}

void Fcn::initialize() {
  // Binds u1..un to the input buffer's elements (valid from here on, fixed for the run) and
  // rebuilds the bytecode once: the step loop only evaluates it.
  double* u = const_cast<double*>(in(0).data());
  t_ = 0;
  for (auto& parser : parsers_) {
    for (long i = 1; i <= highest_u_; ++i) parser->DefineVar(u_name(i), u + (i - 1));
    parser->Eval();
  }
}

void Fcn::output(const Step& step) {
  t_ = step.t;
  double* y = out(0).data();
  for (std::size_t k = 0; k < parsers_.size(); ++k) {
    const double v = parsers_[k]->Eval();
    if (!std::isfinite(v))
      throw run_failure(step, std::string("the expression \"") + texts_[k] + "\" gave " +
                                  (std::isnan(v) ? "NaN" : v > 0 ? "+inf" : "-inf") +
                                  " (a result that is not finite stops the run)");
    y[k] = v;
  }
}

}  // namespace blockrun::blocks
