#include "engine/load/schema.hpp"

#include "engine/solvers/solver.hpp"

namespace blockrun {

namespace {

Json reference() { return {{"type", "string"}, {"pattern", "^\\$[A-Za-z_][A-Za-z0-9_]*$"}}; }

Json param_schema(const ParamSpec& p) {
  Json number = {{"$ref", "#/definitions/number"}};
  Json s;
  switch (p.kind) {
    case ParamKind::Number: s = number; break;
    case ParamKind::Vector: s = {{"$ref", "#/definitions/vector"}}; break;
    case ParamKind::Matrix: s = {{"$ref", "#/definitions/matrix"}}; break;
    case ParamKind::Integer: s = {{"anyOf", {{{"type", "integer"}}, {{"type", "string"}}}}}; break;
    case ParamKind::Bool: s = {{"anyOf", {{{"type", "boolean"}}, reference()}}}; break;
    case ParamKind::String:
    case ParamKind::Definition: s = {{"type", "string"}}; break;
    case ParamKind::Choice: s = {{"anyOf", {{{"enum", p.choices}}, reference()}}}; break;
    case ParamKind::StringList:
      s = {{"anyOf", {{{"type", "array"}, {"items", {{"type", "string"}}}}, {{"type", "string"}}}}};
      break;
    case ParamKind::Json: s = Json::object(); break;
  }
  s["description"] = p.doc;
  if (p.default_value) s["default"] = *p.default_value;
  return s;
}

}  // namespace

// "auto (ode45 when ...), discrete (...), ...": the solver table in one line.
static std::string solver_docs() {
  std::vector<std::string> items;
  for (const SolverKind& kind : solver_table()) items.push_back(kind.name + " (" + kind.doc + ")");
  return join(items);
}

Json diagram_schema(const Registry& registry) {
  Json number = {{"anyOf", {{{"type", "number"}}, {{"type", "string"}}}}};
  Json vector = {{"anyOf", {{{"$ref", "#/definitions/number"}},
                            {{"type", "array"}, {"items", {{"$ref", "#/definitions/number"}}}}}}};
  Json matrix = {{"anyOf", {{{"$ref", "#/definitions/vector"}},
                            {{"type", "array"}, {"items", {{"type", "array"}, {"items", {{"$ref", "#/definitions/number"}}}}}}}}};
  Json port = {{"type", "string"}, {"pattern", "^[A-Za-z0-9_]+(\\.[A-Za-z0-9_]+)?$"}};
  Json link = {{"type", "object"},
               {"additionalProperties", false},
               {"required", {"from", "to"}},
               {"properties",
                {{"from", port}, {"to", {{"anyOf", {port, {{"type", "array"}, {"minItems", 1}, {"items", port}}}}}}}}};

  Json types = Json::array();
  Json cases = Json::array();
  Json definitions = Json::object();
  for (const auto& info : registry.all()) {
    types.push_back(info.type);
    Json params = {{"type", "object"}, {"additionalProperties", false}, {"properties", Json::object()}};
    Json required = Json::array();
    for (const auto& p : info.params) {
      Json ps = param_schema(p);
      if (info.role == StructureRole::Subsystem && p.name == "diagram")
        ps = {{"anyOf", {{{"type", "string"}}, {{"$ref", "#/definitions/subdiagram"}}}}, {"description", p.doc}};
      params["properties"][p.name] = ps;
      if (!p.default_value && !p.optional) required.push_back(p.name);
    }
    if (!required.empty()) params["required"] = required;
    definitions["params_" + info.type] = params;
    Json then = {{"properties", {{"params", {{"$ref", "#/definitions/params_" + info.type}}}}}};
    if (!required.empty()) then["required"] = {"params"};
    cases.push_back({{"if", {{"properties", {{"type", {{"const", info.type}}}}}}}, {"then", then}});
  }
  Json block = {{"type", "object"},
                {"additionalProperties", false},
                {"required", {"name", "type"}},
                {"properties",
                 {{"name", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_]+$"}}},
                  {"type", {{"enum", types}}},
                  {"params", {{"type", "object"}}},
                  {"sample_time", {{"$ref", "#/definitions/vector"}}},
                  {"comment", {{"type", "string"}}}}},
                {"allOf", cases}};
  Json body_properties = {{"blockrun", {{"const", 1}}},
                          {"$schema", {{"type", "string"}}},
                          {"name", {{"type", "string"}}},
                          {"description", {{"type", "string"}}},
                          {"parameters", {{"type", "object"}}},
                          {"blocks", {{"type", "array"}, {"items", {{"$ref", "#/definitions/block"}}}}},
                          {"links", {{"type", "array"}, {"items", {{"$ref", "#/definitions/link"}}}}}};
  for (const DefinitionSection& section : registry.definitions())
    body_properties[section.key] = {{"type", "object"},
                                    {"additionalProperties", {{"type", {"string", "object"}}}},
                                    {"description", section.doc}};
  Json subdiagram = {{"type", "object"}, {"additionalProperties", false}, {"required", {"blocks"}},
                     {"properties", body_properties}};
  Json top_properties = body_properties;
  top_properties["simulation"] = {{"type", "object"},
                                  {"additionalProperties", false},
                                  {"required", {"dt", "t_final"}},
                                  {"properties",
                                   {{"dt", {{"$ref", "#/definitions/number"}, {"description", "the base step in seconds (> 0)"}}},
                                    {"t_final", {{"$ref", "#/definitions/number"}, {"description", "the end time (>= t_start)"}}},
                                    {"t_start", {{"$ref", "#/definitions/number"}, {"default", 0}}},
                                    {"seed", {{"type", "integer"}, {"minimum", 0}, {"default", 0},
                                              {"description", "the run's seed for random sources"}}},
                                    {"solver", {{"enum", solver_names()},
                                                {"default", "auto"},
                                                {"description", "how continuous states are integrated: " + solver_docs()}}},
                                    {"rtol", {{"$ref", "#/definitions/number"},
                                              {"description", solver_names(SolverKind::Step::Variable) + ": relative tolerance (default 1e-6)"}}},
                                    {"atol", {{"$ref", "#/definitions/number"},
                                              {"description", solver_names(SolverKind::Step::Variable) + ": absolute tolerance (default 1e-8)"}}},
                                    {"max_step", {{"$ref", "#/definitions/number"},
                                                  {"description", solver_names(SolverKind::Step::Variable) + ": the largest internal step (default dt)"}}},
                                    {"zero_crossing", {{"type", "boolean"}, {"default", true},
                                                       {"description", solver_names(SolverKind::Step::Variable) +
                                                                           ": locate discontinuities in time (events)"}}},
                                    {"max_consecutive_events",
                                     {{"type", "integer"}, {"minimum", 1}, {"default", 1000},
                                      {"description", "events less than 1e-9*max(1, |t|) apart allowed in a row before the run stops"}}},
                                    {"algebraic_loops",
                                     {{"enum", {"error", "solve"}}, {"default", "error"},
                                      {"description", "a loop of direct-feedthrough paths: refused, or solved by Newton's method at every evaluation"}}}}}};
  definitions["number"] = number;
  definitions["vector"] = vector;
  definitions["matrix"] = matrix;
  definitions["link"] = link;
  definitions["block"] = block;
  definitions["subdiagram"] = subdiagram;
  return {{"$schema", "http://json-schema.org/draft-07/schema#"},
          {"title", "blockrun diagram, format version 1"},
          {"type", "object"},
          {"additionalProperties", false},
          {"required", {"blockrun", "simulation", "blocks"}},
          {"properties", top_properties},
          {"definitions", definitions}};
}

}  // namespace blockrun
