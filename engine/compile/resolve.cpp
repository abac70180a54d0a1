#include "engine/compile/resolve.hpp"

#include <cmath>
#include <tuple>

#include "engine/names.hpp"

namespace blockrun {

namespace {
Params::Value convert(const ParamSpec& spec, const Json& written, const Json& value, const std::string& via,
                      const ParameterScope& scope, const ResolveContext& context);
}

namespace {
// convert_param with the scope given apart from the context (a default names no parameters).
Params::Value convert_in_scope(const ParamSpec& spec, const Json& written, const ParameterScope* scope_or_none,
                               const ResolveContext& context) {
  static const ParameterScope no_parameters;
  const ParameterScope& scope = scope_or_none ? *scope_or_none : no_parameters;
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
}  // namespace

Params::Value convert_param(const ParamSpec& spec, const Json& written, const ResolveContext& context) {
  return convert_in_scope(spec, written, context.scope, context);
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
    case ParamKind::Definition: {
      if (!value.is_string())
        throw Error("expected the name of a " + spec.entry + ", found " + std::string(value.type_name()));
      if (!context.definition) throw Error("no " + spec.section + " are known here");
      return context.definition(spec, value.get<std::string>());
    }
    case ParamKind::Json:
      return written;
  }
  throw Error("unsupported parameter kind");
}
}  // namespace

namespace {
// The `$NAME`s written inside the given string parameters (a Fcn's run-time expressions, docs/diagram-format.md#48-simulinks-common-blocks),
// with the scope's scalar values, in the entry kExpressionScope: {"values": {NAME: value, ...},
// "names": [every name of the scope, for hints]}. A name that is not a scalar is left out; the
// block refuses it, since only it knows whether its strings are expressions.
void record_expression_scope(const BlockInfo& info, const Json& given, const ResolveContext& context,
                             Params& params) {
  if (!given.is_object() || !context.scope) return;
  Json values;  // an object once a name is found (most blocks have none: nothing is made for them)
  bool any = false;
  const auto scan = [&](const std::string& text) {
    for (std::size_t at = text.find('$'); at != std::string::npos; at = text.find('$', at + 1)) {
      // $NAME: [A-Za-z_][A-Za-z0-9_]* (scanned by hand: a regex per string cost more than the block)
      std::size_t end = at + 1;
      if (end == text.size() || !is_name_start(text[end])) continue;
      while (end < text.size() && is_name_char(text[end])) ++end;
      any = true;
      if (values.is_null()) values = Json::object();
      const std::string name = text.substr(at + 1, end - at - 1);
      at = end - 1;
      try {
        if (const std::optional<double> v = context.scope->scalar(name)) values[name] = *v;
      } catch (const Error&) {
        // not a scalar: left out
      }
    }
  };
  for (const ParamSpec& spec : info.params) {
    if (spec.kind != ParamKind::String && spec.kind != ParamKind::StringList) continue;
    const auto found = given.find(spec.name);
    if (found == given.end()) continue;
    const Json& value = *found;
    if (value.is_string()) scan(value.get_ref<const std::string&>());
    if (value.is_array())
      for (const auto& e : value)
        if (e.is_string()) scan(e.get_ref<const std::string&>());
  }
  if (!any) return;
  params.set(kExpressionScope, Json{{"values", values}, {"names", context.scope->names()}}, false, {});
}
}  // namespace

Params resolve_params(const BlockInfo& info, const Json& given, const std::string& block_path,
                      Where where, const ResolveContext& context) {
  where.block = block_path;
  where.type = info.type;
  Params params(std::move(where));
  // The block's place, with its path and type (params is unshared here, so this stays valid).
  const Where& block_where = params.where();
  params.set_base_dir(context.base_dir);
  params.reserve(info.params.size());
  // Where a given parameter is written: its line and column, the block's file. Built only for
  // a message; a value keeps just its line and column.
  const auto position = [&](const std::string& name) {
    return context.position ? context.position(context.block_node, name) : std::pair<int, int>{0, 0};
  };
  const auto located = [&](const std::string& name) {
    Where w = block_where;
    std::tie(w.line, w.column) = position(name);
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
    for (const auto& [name, value] : given.get_ref<const Json::object_t&>()) {
      if (!info.find_param(name))
        throw Error("unknown parameter '" + name + "' for " + info.type, located(name), did_you_mean(name, info.param_names()));
    }
  }
  for (const ParamSpec& spec : info.params) {
    const auto found = given.is_object() ? given.find(spec.name) : given.end();
    const bool is_given = given.is_object() && found != given.end();
    if (!is_given && !spec.default_value) {
      if (spec.optional) continue;
      throw Error("missing parameter '" + spec.name + "' (" + spec.doc + ")", block_where);
    }
    const Json& value = is_given ? *found : *spec.default_value;
    try {
      // A default names no parameters, so it is converted without the scope.
      Params::Value converted = convert_in_scope(spec, value, is_given ? context.scope : nullptr, context);
      const auto [line, column] = is_given ? position(spec.name) : std::pair<int, int>{block_where.line, block_where.column};
      params.set(spec.name, std::move(converted), is_given, line, column);
    } catch (const Error& e) {
      Where here = is_given ? located(spec.name) : block_where;
      here.parameter = spec.name;
      throw e.with_where(here);
    }
  }
  record_expression_scope(info, given, context, params);
  return params;
}

}  // namespace blockrun
