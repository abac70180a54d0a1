#include "engine/compile/parameter_scope.hpp"

#include <algorithm>
#include <cmath>

#include "engine/names.hpp"

namespace blockrun {

// "$NAME", NAME = [A-Za-z_][A-Za-z0-9_]*. Scanned by hand: libstdc++'s std::regex recurses once
// per character matched, so a long string overflows the stack.
bool is_reference(const Json& value, std::string* name) {
  if (!value.is_string()) return false;
  const std::string& s = value.get_ref<const std::string&>();
  if (s.size() < 2 || s[0] != '$' || !is_name_start(s[1])) return false;
  for (std::size_t i = 2; i < s.size(); ++i)
    if (!is_name_char(s[i])) return false;
  if (name) *name = s.substr(1);
  return true;
}

void ParameterScope::declare(const std::string& name, Json raw, Where where) {
  if (!contains(name)) order_.push_back(name);
  Entry& entry = entries_[name];
  entry = Entry();
  entry.raw = std::move(raw);
  entry.where = std::move(where);
}

void ParameterScope::override_value(const std::string& name, Json value, Where where) {
  Entry& e = entries_.at(name);
  e.raw = std::move(value);
  e.where = std::move(where);
  e.done = false;
}

const Json& ParameterScope::value(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end())
    throw Error("unknown parameter '$" + name + "'", {},
                order_.empty() ? "this diagram declares no parameters" : did_you_mean(name, order_));
  const Entry& e = it->second;
  if (e.done) return e.resolved;
  if (e.resolving) {
    // The cycle: from where `name` started resolving back to it ("a -> b -> a").
    const auto first = std::find(resolving_.begin(), resolving_.end(), name);
    std::vector<std::string> cycle(first, resolving_.end());
    cycle.push_back(name);
    Where w = e.where;
    if (w.field.empty()) w.field = "parameter '" + name + "'";
    throw Error("is defined in terms of itself: " + join(cycle, " -> "), w,
                "give one of them a value that does not name the others");
  }
  e.resolving = true;
  resolving_.push_back(name);
  try {
    e.resolved = evaluate(e.raw, e.where);
  } catch (const Error& error) {
    e.resolving = false;
    resolving_.pop_back();
    Where w = e.where;
    if (w.field.empty()) w.field = "parameter '" + name + "'";
    throw error.with_where(w);
  }
  e.resolving = false;
  resolving_.pop_back();
  e.done = true;
  return e.resolved;
}

namespace {
// The parameters a value as written names: a "$NAME" reference's, an expression's $NAMEs, and
// those of an array's elements (objects are not evaluated, so they name none).
void names_in(const Json& raw, std::vector<std::string>& out) {
  if (raw.is_string()) {
    for (std::string& name : dollar_names(raw.get_ref<const std::string&>())) out.push_back(std::move(name));
  } else if (raw.is_array()) {
    for (const Json& element : raw) names_in(element, out);
  }
}
}  // namespace

void ParameterScope::check_references() const {
  // Depth first, with a stack of its own (a chain of many parameters costs no native stack): each
  // parameter is entered once; one met again while it is on the path closes a cycle.
  enum class Mark { New, OnPath, Done };
  std::map<std::string, Mark> marks;
  struct Visit {
    std::string name;
    std::vector<std::string> names;  // the parameters its value names
    std::size_t next = 0;
  };
  std::vector<Visit> path;
  const auto where_of = [&](const std::string& name) {
    Where w = entries_.at(name).where;
    if (w.field.empty()) w.field = "parameter '" + name + "'";
    return w;
  };
  const auto enter = [&](const std::string& name) {
    marks[name] = Mark::OnPath;
    Visit visit{name, {}, 0};
    names_in(entries_.at(name).raw, visit.names);
    path.push_back(std::move(visit));
  };
  for (const std::string& start : order_) {
    if (marks[start] != Mark::New) continue;
    enter(start);
    while (!path.empty()) {
      Visit& top = path.back();
      if (top.next == top.names.size()) {
        marks[top.name] = Mark::Done;
        path.pop_back();
        continue;
      }
      const std::string named = top.names[top.next++];
      if (!contains(named))
        throw Error("unknown parameter '$" + named + "'", where_of(top.name), did_you_mean(named, order_));
      const Mark mark = marks[named];
      if (mark == Mark::Done) continue;
      if (mark == Mark::OnPath) {
        std::vector<std::string> cycle;
        auto at = std::find_if(path.begin(), path.end(), [&](const Visit& v) { return v.name == named; });
        for (; at != path.end(); ++at) cycle.push_back(at->name);
        cycle.push_back(named);
        throw Error("is defined in terms of itself: " + join(cycle, " -> "), where_of(named),
                    "give one of them a value that does not name the others");
      }
      enter(named);
    }
  }
}

Json ParameterScope::evaluate(const Json& raw, const Where& where) const {
  std::string ref;
  if (is_reference(raw, &ref)) return value(ref);
  if (raw.is_number()) {
    if (!std::isfinite(raw.get<double>()))
      throw Error("number is not finite", where, "write infinity as \"inf\"");
    return raw;
  }
  if (raw.is_string()) {
    const std::string& text = raw.get_ref<const std::string&>();
    try {
      return evaluate_expression(text, *this, true);
    } catch (const Error&) {
      // A string that is not an expression is a string value (a method name, a file), unless
      // it was meant as one: it names a parameter.
      if (text.find('$') != std::string::npos) throw;
      return raw;
    }
  }
  if (raw.is_array()) {
    Json out = Json::array();
    for (const auto& element : raw) {
      if (element.is_string() && !is_reference(element)) {
        out.push_back(evaluate_expression(element.get<std::string>(), *this, true));
      } else {
        out.push_back(evaluate(element, where));
      }
    }
    return out;
  }
  return raw;
}

std::optional<double> ParameterScope::scalar(const std::string& name) const {
  if (!contains(name)) return std::nullopt;
  const Json& v = value(name);
  if (v.is_number()) return v.get<double>();
  if (v.is_array() && v.size() == 1 && v[0].is_number()) return v[0].get<double>();
  throw Error("parameter '$" + name + "' is " + (v.is_array() ? "an array" : std::string(v.type_name())) +
                  "; an expression needs a scalar",
              entries_.at(name).where);
}

namespace {
double element(const Json& v, const ExpressionScope& scope, bool allow_inf) {
  double x;
  if (v.is_number()) {
    x = v.get<double>();
  } else if (v.is_string()) {
    return evaluate_expression(v.get<std::string>(), scope, allow_inf);
  } else {
    throw Error(std::string("expected a number or an expression, found ") + v.type_name());
  }
  if (std::isnan(x)) throw Error("number is NaN");
  if (std::isinf(x) && !allow_inf)
    throw Error("number is not finite", {}, "infinity is accepted only where a limit is meant");
  return x;
}
}  // namespace

Eigen::MatrixXd json_to_matrix(const Json& value, const ExpressionScope& scope, bool allow_inf) {
  if (!value.is_array()) return Eigen::MatrixXd::Constant(1, 1, element(value, scope, allow_inf));
  if (value.empty()) throw Error("empty array: expected at least one number");
  if (!value[0].is_array()) {
    Eigen::MatrixXd m(value.size(), 1);
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (value[i].is_array()) throw Error("mixes numbers and arrays: write a matrix as an array of rows");
      m(i, 0) = element(value[i], scope, allow_inf);
    }
    return m;
  }
  const std::size_t cols = value[0].size();
  if (cols == 0) throw Error("empty row: expected at least one number");
  Eigen::MatrixXd m(value.size(), cols);
  for (std::size_t r = 0; r < value.size(); ++r) {
    if (!value[r].is_array()) throw Error("mixes numbers and arrays: write a matrix as an array of rows");
    if (value[r].size() != cols)
      throw Error("row " + std::to_string(r + 1) + " has " + std::to_string(value[r].size()) +
                  " numbers but row 1 has " + std::to_string(cols));
    for (std::size_t c = 0; c < cols; ++c) m(r, c) = element(value[r][c], scope, allow_inf);
  }
  return m;
}

}  // namespace blockrun
