// A diagram's named parameters (docs/diagram-format.md#1-a-diagram-file): `$NAME` in a block parameter takes the value.
// Each diagram has its own scope (subsystems see only their own parameters).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/error.hpp"
#include "engine/expression.hpp"
#include "engine/params.hpp"

namespace blockrun {

class ParameterScope final : public ExpressionScope {
 public:
  // A parameter as written: a number, an array, a string expression, "$OTHER", a string, a bool.
  void declare(const std::string& name, Json raw, Where where);
  // Replaces a declared parameter's value with one already evaluated (--set, a parent's value).
  void override_value(const std::string& name, Json value, Where where);

  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  // The resolved value: expressions evaluated (numbers, arrays of numbers), strings and bools kept.
  const Json& value(const std::string& name) const;
  std::optional<double> scalar(const std::string& name) const override;
  std::vector<std::string> names() const override { return order_; }
  const Where& where(const std::string& name) const { return entries_.at(name).where; }
  // Evaluates a value written in this scope: "$NAME" takes the parameter's value, expression
  // strings become numbers (also inside arrays), other strings, bools and objects stay.
  Json evaluate(const Json& raw, const Where& where = {}) const;
  // Follows every parameter's `$NAME`s (references and expressions, also inside arrays), so that
  // one defined from itself (a cycle) or naming a parameter the scope lacks is refused at its own
  // place, whether a block uses it or not (docs/diagram-format.md#parameters-and-expressions).
  // Evaluates nothing: what a value evaluates to is checked where it is used.
  void check_references() const;

 private:
  struct Entry {
    Json raw;
    Where where;
    mutable Json resolved;
    mutable bool done = false;
    mutable bool resolving = false;
  };
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
  mutable std::vector<std::string> resolving_;  // the parameters being resolved, outermost first
};

// A parameter value is a `$NAME` reference when it is a string that is exactly "$NAME".
bool is_reference(const Json& value, std::string* name = nullptr);

// JSON to a matrix: a number (1x1), an array (a column vector), an array of arrays (rows);
// strings are expressions in `scope`. Infinity only with `allow_inf`.
Eigen::MatrixXd json_to_matrix(const Json& value, const ExpressionScope& scope, bool allow_inf);

}  // namespace blockrun
