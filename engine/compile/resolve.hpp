// From a block's `params` as written to the typed values its constructor reads.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "engine/compile/parameter_scope.hpp"
#include "engine/load/json_source.hpp"

namespace blockrun {

struct ResolveContext {
  const ParameterScope* scope = nullptr;
  // The entry of the section spec.section that a Definition parameter names, looked up outwards
  // through the enclosing diagrams.
  std::function<std::shared_ptr<const Definition>(const ParamSpec& spec, const std::string& name)> definition;
  // The line and column where a parameter's value is written (in the block's file), for messages;
  // {0, 0} when unknown. Of the block whose node (in its diagram's document) is `block_node`:
  // a context serves every block of a diagram.
  std::function<std::pair<int, int>(std::uint32_t block_node, const std::string& param)> position;
  std::uint32_t block_node = 0;
  std::string base_dir;  // the diagram file's folder
};

// Checks every given parameter against the type's declaration (unknown names are refused with
// the nearest one), fills defaults, and converts each value to its kind. `block_where` is where the
// block is written (file, line, column): its block and type are set here, to `block_path` and
// info.type.
Params resolve_params(const BlockInfo& info, const Json& given, const std::string& block_path,
                      Where block_where, const ResolveContext& context);
// The same for params held in a document (a block loaded from a file, DiagramBlock::params_node;
// kNoNode when it has none), read where they are: the usual values directly, the others through
// their JSON, with the same refusals.
Params resolve_params(const BlockInfo& info, const JsonDocument& document, std::uint32_t params_node,
                      const std::string& block_path, Where block_where, const ResolveContext& context);

// The hidden entry of Params that holds the scalar values of the `$NAME`s written inside a block's
// string parameters (for blocks whose strings are run-time expressions, such as Fcn):
// {"values": {NAME: value}, "names": [the scope's names]}; absent when no string names one.
inline constexpr const char* kExpressionScope = "$expression_scope";

// Converts one value to a parameter's kind (used for parameters and for their defaults).
Params::Value convert_param(const ParamSpec& spec, const Json& value, const ResolveContext& context);

}  // namespace blockrun
