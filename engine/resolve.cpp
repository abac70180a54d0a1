#include "engine/resolve.hpp"

#include <cmath>
#include <regex>

namespace blockrun {

namespace {
Params::Value convert(const ParamSpec& spec, const Json& written, const Json& value, const std::string& via,
                      const ParameterScope& scope, const ResolveContext& context);
}

Params::Value convert_param(const ParamSpec& spec, const Json& written, const ResolveContext& context) {
  static const ParameterScope no_parameters;
  const ParameterScope& scope = context.scope ? *context.scope : no_parameters;
  std::string ref;
  if (!is_reference(written, &ref)) return convert(spec, written, written, "", scope, context);
  const Json& value = scope.value(ref);
  try {
    return convert(spec, written, value, " (from $" + ref + ")", scope, context);
  } catch (const Error& e) {
    if (e.message().find("$" + ref) != std::string::npos) throw;
    throw Error(e.message() + " (the value of $" + ref + ")", e.where(), e.hint());
  }
}

namespace {
Params::Value convert(const ParamSpec& spec, const Json& written, const Json& value, const std::string& via,
                      const ParameterScope& scope, const ResolveContext& context) {

  switch (spec.kind) {
    case ParamKind::Number:
    case ParamKind::Vector:
    case ParamKind::Matrix: {
      if (value.is_boolean() || value.is_object() || value.is_null())
        throw Error(std::string("expected a number, found ") + value.type_name() + via);
      Eigen::MatrixXd m = json_to_matrix(value, scope, spec.allow_inf);
      if (spec.kind == ParamKind::Number && m.size() != 1)
        throw Error("expected a scalar, found a " + Size::of(m).str() + " value" + via);
      if (spec.kind == ParamKind::Vector && m.cols() != 1)
        throw Error("expected a vector (an array of numbers), found a " + Size::of(m).str() + " matrix" + via);
      return m;
    }
    case ParamKind::Integer: {
      if (!value.is_number() && !value.is_string())
        throw Error(std::string("expected a whole number, found ") + value.type_name() + via);
      const double x = json_to_matrix(value, scope, false)(0, 0);
      if (x != std::floor(x)) throw Error("expected a whole number, found " + value.dump() + via);
      return static_cast<long>(x);
    }
    case ParamKind::Bool:
      if (!value.is_boolean()) throw Error(std::string("expected true or false, found ") + value.dump() + via);
      return value.get<bool>();
    case ParamKind::String:
      if (!value.is_string()) throw Error(std::string("expected a string, found ") + value.type_name() + via);
      return value.get<std::string>();
    case ParamKind::Choice: {
      if (!value.is_string())
        throw Error(std::string("expected one of: ") + join(spec.choices) + "; found " + value.dump() + via);
      const std::string s = value.get<std::string>();
      for (const auto& c : spec.choices)
        if (c == s) return s;
      throw Error("'" + s + "' is not a choice" + via, {}, did_you_mean(s, spec.choices));
    }
    case ParamKind::StringList: {
      if (value.is_string()) return std::vector<std::string>{value.get<std::string>()};
      if (!value.is_array()) throw Error(std::string("expected an array of strings, found ") + value.type_name() + via);
      std::vector<std::string> out;
      for (const auto& e : value) {
        if (!e.is_string()) throw Error("expected an array of strings, found an element " + e.dump() + via);
        out.push_back(e.get<std::string>());
      }
      return out;
    }
    case ParamKind::Robot: {
      if (!value.is_string()) throw Error(std::string("expected the name of a robot, found ") + value.type_name());
      if (!context.robot) throw Error("no robots are known here");
      return context.robot(value.get<std::string>());
    }
    case ParamKind::Json:
      return written;
  }
  throw Error("unsupported parameter kind");
}
}  // namespace

namespace {
// The `$NAME`s written inside the given string parameters (a Fcn's run-time expressions, spec 4.8),
// with the scope's scalar values, in the entry kExpressionScope: {"values": {NAME: value, ...},
// "names": [every name of the scope, for hints]}. A name that is not a scalar is left out; the
// block refuses it, since only it knows whether its strings are expressions.
void record_expression_scope(const BlockInfo& info, const Json& given, const ResolveContext& context,
                             Params& params) {
  static const std::regex dollar_name(R"(\$([A-Za-z_][A-Za-z0-9_]*))");
  if (!given.is_object() || !context.scope) return;
  Json values = Json::object();
  bool any = false;
  for (const ParamSpec& spec : info.params) {
    if ((spec.kind != ParamKind::String && spec.kind != ParamKind::StringList) || !given.contains(spec.name)) continue;
    const Json& value = given.at(spec.name);
    std::vector<std::string> texts;
    if (value.is_string()) texts.push_back(value.get<std::string>());
    if (value.is_array())
      for (const auto& e : value)
        if (e.is_string()) texts.push_back(e.get<std::string>());
    for (const std::string& text : texts)
      for (std::sregex_iterator it(text.begin(), text.end(), dollar_name), end; it != end; ++it) {
        any = true;
        const std::string name = (*it)[1].str();
        try {
          if (const std::optional<double> v = context.scope->scalar(name)) values[name] = *v;
        } catch (const Error&) {
          // not a scalar: left out
        }
      }
  }
  if (!any) return;
  params.set(kExpressionScope, Json{{"values", values}, {"names", context.scope->names()}}, false, {});
}
}  // namespace

Params resolve_params(const BlockInfo& info, const Json& given, const std::string& block_path,
                      const Where& block_where, const ResolveContext& context) {
  Params params(block_path, info.type, block_where);
  params.set_base_dir(context.base_dir);
  auto located = [&](const std::string& name) {
    Where w = context.locate ? context.locate(name) : Where{};
    w.file = w.file.empty() ? block_where.file : w.file;
    w.block = block_path;
    w.type = info.type;
    w.parameter = name;
    return w;
  };

  if (!given.is_null() && !given.is_object()) {
    Where w = block_where;
    w.field = "params";
    throw Error("'params' must be an object of name: value", w);
  }
  if (given.is_object()) {
    for (const auto& [name, value] : given.items()) {
      const ParamSpec* spec = info.find_param(name);
      if (!spec) {
        Where w = located(name);
        throw Error("unknown parameter '" + name + "' for " + info.type, w, did_you_mean(name, info.param_names()));
      }
    }
  }
  for (const ParamSpec& spec : info.params) {
    const bool is_given = given.is_object() && given.contains(spec.name);
    if (!is_given && !spec.default_value) {
      if (spec.optional) continue;
      throw Error("missing parameter '" + spec.name + "' (" + spec.doc + ")", block_where);
    }
    const Json& value = is_given ? given.at(spec.name) : *spec.default_value;
    Where w = is_given ? located(spec.name) : block_where;
    try {
      ResolveContext ctx = context;
      if (!is_given) ctx.scope = nullptr;  // defaults name no parameters
      params.set(spec.name, convert_param(spec, value, ctx), is_given, w);
    } catch (const Error& e) {
      Where here = w;
      here.parameter = spec.name;
      throw e.with_where(here);
    }
  }
  record_expression_scope(info, given, context, params);
  return params;
}

}  // namespace blockrun
