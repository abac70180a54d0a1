#include "engine/compile/resolve.hpp"

#include <cmath>
#include <optional>
#include <string_view>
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

namespace {
// A block's params as written, as JSON (a model built by hand, a test's).
class JsonParams {
 public:
  JsonParams(const Json& given, const ResolveContext& context) : given_(given), context_(context) {}
  using Member = const Json*;
  static constexpr Member kAbsent = nullptr;  // not given

  bool is_null() const { return given_.is_null(); }
  bool is_object() const { return given_.is_object(); }
  template <class F>
  void for_each_name(F&& f) const {
    for (const auto& [name, value] : given_.get_ref<const Json::object_t&>()) f(std::string_view(name));
  }
  Member find(const std::string& name) const {
    const auto found = given_.find(name);
    return found == given_.end() ? nullptr : &*found;
  }
  Params::Value convert(const ParamSpec& spec, Member member) const {
    return convert_in_scope(spec, *member, context_.scope, context_);
  }
  std::pair<int, int> position(std::string_view name) const { return position(std::string(name)); }
  std::pair<int, int> position(const std::string& name) const {
    return context_.position ? context_.position(context_.block_node, name) : std::pair<int, int>{0, 0};
  }
  std::pair<int, int> position(const ParamSpec& spec, Member) const { return position(spec.name); }
  void record_expression_scope(const BlockInfo& info, Params& params) const {
    blockrun::record_expression_scope(info, given_, context_, params);
  }

 private:
  const Json& given_;
  const ResolveContext& context_;
};

// A block's params where its diagram's document holds them: each value converted from its node,
// the usual ones (a number, a vector of numbers, a plain string, a boolean) directly, any other
// through its JSON, so that every refusal says what the JSON path says.
class DocumentParams {
 public:
  DocumentParams(const JsonDocument& doc, std::uint32_t node, const ResolveContext& context)
      : doc_(doc), node_(node), context_(context) {}
  using Member = std::uint32_t;  // the value's node
  static constexpr Member kAbsent = JsonDocument::kNoNode;  // not given

  bool is_null() const { return node_ == JsonDocument::kNoNode || doc_.kind(node_) == JsonKind::Null; }
  bool is_object() const { return node_ != JsonDocument::kNoNode && doc_.kind(node_) == JsonKind::Object; }
  template <class F>
  void for_each_name(F&& f) const {
    for (std::size_t i = 0; i < doc_.size(node_); ++i) f(doc_.key(doc_.element(node_, i)));
  }
  Member find(const std::string& name) const { return doc_.child(node_, name).value_or(JsonDocument::kNoNode); }
  Params::Value convert(const ParamSpec& spec, Member member) const {
    if (std::optional<Params::Value> value = convert_plain(spec, member)) return std::move(*value);
    return convert_in_scope(spec, doc_.json(member), context_.scope, context_);
  }
  std::pair<int, int> position(std::string_view name) const {
    const std::optional<std::uint32_t> member = doc_.child(node_, name);
    return member ? doc_.position(*member) : std::pair<int, int>{0, 0};
  }
  std::pair<int, int> position(const ParamSpec&, Member member) const { return doc_.position(member); }
  // Only for a block whose string parameters write a '$' (most write none: nothing is made).
  void record_expression_scope(const BlockInfo& info, Params& params) const {
    if (!context_.scope) return;
    bool any = false;
    for (const ParamSpec& spec : info.params) {
      if (spec.kind != ParamKind::String && spec.kind != ParamKind::StringList) continue;
      const Member member = find(spec.name);
      if (member == kAbsent) continue;
      any = any || has_dollar(member);
      for (std::size_t i = 0; i < doc_.size(member) && !any; ++i) any = has_dollar(doc_.element(member, i));
    }
    if (any) blockrun::record_expression_scope(info, doc_.json(node_), context_, params);
  }

 private:
  bool has_dollar(std::uint32_t node) const { return doc_.string(node).find('$') != std::string_view::npos; }
  // A number node as a double, as nlohmann's get<double>() makes it; none for another kind (or a
  // value the JSON path refuses, though the parser reads no infinity).
  std::optional<double> finite_number(std::uint32_t node) const {
    const JsonDocument::Node& n = doc_.nodes[node];
    double x = 0;
    switch (n.value_kind()) {
      case JsonKind::Integer: x = static_cast<double>(n.integer()); break;
      case JsonKind::Unsigned: x = static_cast<double>(n.unsigned_integer()); break;
      case JsonKind::Float: x = n.number(); break;
      default: return std::nullopt;
    }
    if (!std::isfinite(x)) return std::nullopt;
    return x;
  }
  // The value, when it is one of the usual ones and valid; none for convert_in_scope to take
  // (a $NAME, an expression, a matrix, a definition, anything refused).
  std::optional<Params::Value> convert_plain(const ParamSpec& spec, std::uint32_t node) const {
    const JsonKind kind = doc_.kind(node);
    switch (spec.kind) {
      case ParamKind::Number:
      case ParamKind::Vector:
      case ParamKind::Matrix:
        if (const std::optional<double> x = finite_number(node)) return Eigen::MatrixXd::Constant(1, 1, *x);
        if (kind == JsonKind::Array && spec.kind != ParamKind::Number && doc_.size(node) > 0) {
          Eigen::MatrixXd m(static_cast<Eigen::Index>(doc_.size(node)), 1);
          for (std::size_t i = 0; i < doc_.size(node); ++i) {
            const std::optional<double> x = finite_number(doc_.element(node, i));
            if (!x) return std::nullopt;
            m(static_cast<Eigen::Index>(i), 0) = *x;
          }
          return m;
        }
        return std::nullopt;
      case ParamKind::Integer:
        if (const std::optional<double> x = finite_number(node); x && *x == std::floor(*x)) return static_cast<long>(*x);
        return std::nullopt;
      case ParamKind::Bool:
        if (kind == JsonKind::Boolean) return doc_.nodes[node].boolean();
        return std::nullopt;
      case ParamKind::String:
        if (kind == JsonKind::String && !has_dollar(node)) return std::string(doc_.string(node));
        return std::nullopt;
      case ParamKind::Choice:
        if (kind == JsonKind::String && !has_dollar(node))
          for (const std::string& choice : spec.choices)
            if (choice == doc_.string(node)) return choice;
        return std::nullopt;
      default:
        return std::nullopt;
    }
  }

  const JsonDocument& doc_;
  const std::uint32_t node_;
  const ResolveContext& context_;
};

template <class Given>
Params resolve_given(const BlockInfo& info, const Given& given, const std::string& block_path, Where where,
                     const ResolveContext& context) {
  Params params(std::move(where), block_path, info.type);
  // The block's place, with its path and type (params is unshared here, so this stays valid).
  const Where& block_where = params.where();
  params.set_base_dir(context.base_dir);
  params.reserve(info.params.size());
  // Where a given parameter is written: its line and column, the block's file. Built only for
  // a message; a value keeps just its line and column.
  const auto located = [&](std::string_view name) {
    Where w = block_where;
    std::tie(w.line, w.column) = given.position(name);
    w.parameter = name;
    return w;
  };

  if (!given.is_null() && !given.is_object()) {
    Where w = block_where;
    w.field = "params";
    throw Error("'params' must be an object of name: value", w);
  }
  if (given.is_object()) {
    given.for_each_name([&](std::string_view name) {
      if (!info.find_param(name))
        throw Error("unknown parameter '" + std::string(name) + "' for " + info.type, located(name),
                    did_you_mean(std::string(name), info.param_names()));
    });
  }
  for (const ParamSpec& spec : info.params) {
    const typename Given::Member member = given.is_object() ? given.find(spec.name) : Given::kAbsent;
    const bool is_given = member != Given::kAbsent;
    if (!is_given && !spec.default_value) {
      if (spec.optional) continue;
      throw Error("missing parameter '" + spec.name + "' (" + spec.doc + ")", block_where);
    }
    try {
      // A default names no parameters, so it is converted without the scope.
      if (!is_given) {
        params.set(spec.name, convert_in_scope(spec, *spec.default_value, nullptr, context), false, block_where.line,
                   block_where.column);
        continue;
      }
      Params::Value converted = given.convert(spec, member);
      const auto [line, column] = given.position(spec, member);
      params.set(spec.name, std::move(converted), true, line, column);
    } catch (const Error& e) {
      Where here = is_given ? located(spec.name) : block_where;
      here.parameter = spec.name;
      throw e.with_where(here);
    }
  }
  given.record_expression_scope(info, params);
  return params;
}
}  // namespace

Params resolve_params(const BlockInfo& info, const Json& given, const std::string& block_path, Where where,
                      const ResolveContext& context) {
  return resolve_given(info, JsonParams(given, context), block_path, std::move(where), context);
}

Params resolve_params(const BlockInfo& info, const JsonDocument& document, std::uint32_t params_node,
                      const std::string& block_path, Where where, const ResolveContext& context) {
  return resolve_given(info, DocumentParams(document, params_node, context), block_path, std::move(where), context);
}

}  // namespace blockrun
