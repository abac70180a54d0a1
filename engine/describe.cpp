#include "engine/describe.hpp"
#include "engine/solvers/solver.hpp"

#include <map>
#include <sstream>

namespace blockrun {

namespace {

std::string wrap(const std::string& text, std::size_t width, const std::string& indent) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

std::string kind_text(const ParamSpec& p) {
  if (p.kind == ParamKind::Choice) return join(p.choices, " | ");
  std::string kind = to_string(p.kind);
  if (p.allow_inf) kind += ", inf allowed";
  return kind;
}

}  // namespace

std::string list_blocks(const Registry& registry) {
  std::map<std::string, std::vector<const BlockInfo*>> families;
  std::vector<std::string> order;
  for (const auto& info : registry.all()) {
    if (!families.count(info.family)) order.push_back(info.family);
    families[info.family].push_back(&info);
  }
  std::string out;
  for (const auto& family : order) {
    out += family + ":\n";
    for (const BlockInfo* info : families[family]) {
      std::string first = info->doc.substr(0, info->doc.find(". ") == std::string::npos ? info->doc.size()
                                                                                       : info->doc.find(". ") + 1);
      if (first.size() > 90) first = first.substr(0, 87) + "...";
      std::string name = "  " + info->type;
      name.resize(std::max<std::size_t>(name.size() + 1, 24), ' ');
      out += name + first + "\n";
    }
  }
  out += "\n`blockrun --describe TYPE` for a block's ports and parameters.\n";
  return out;
}

std::string describe_block(const BlockInfo& info) {
  std::string out = info.type + " (" + info.family + ")\n\n" + wrap(info.doc, 88, "  ") + "\n";
  auto ports = [&](const char* title, const std::vector<PortDoc>& list) {
    out += std::string(title) + ":\n";
    if (list.empty()) out += "  (none)\n";
    for (const auto& p : list) out += "  " + p.name + "  " + p.doc + "\n";
  };
  ports("Inputs", info.inputs);
  ports("Outputs", info.outputs);
  out += "Parameters:\n";
  if (info.params.empty()) out += "  (none)\n";
  for (const auto& p : info.params) {
    std::string head = "  " + p.name + " (" + kind_text(p) + ")";
    if (p.default_value) head += ", default " + p.default_value->dump();
    else if (p.optional) head += ", optional";
    else head += ", required";
    out += head + "\n" + wrap(p.doc, 84, "      ");
  }
  return out;
}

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
    case ParamKind::Robot: s = {{"type", "string"}}; break;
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
                          {"robots", {{"type", "object"}, {"additionalProperties", {{"type", {"string", "object"}}}}}},
                          {"blocks", {{"type", "array"}, {"items", {{"$ref", "#/definitions/block"}}}}},
                          {"links", {{"type", "array"}, {"items", {{"$ref", "#/definitions/link"}}}}}};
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
                                                {"description", "how continuous states are integrated: auto (ode45 with "
                                                                "continuous state, else discrete), discrete, ode1, ode2, "
                                                                "ode4 (fixed step dt), ode45, cvode (variable step)"}}},
                                    {"rtol", {{"$ref", "#/definitions/number"},
                                              {"description", "ode45 and cvode: relative tolerance (default 1e-6)"}}},
                                    {"atol", {{"$ref", "#/definitions/number"},
                                              {"description", "ode45 and cvode: absolute tolerance (default 1e-8)"}}},
                                    {"max_step", {{"$ref", "#/definitions/number"},
                                                  {"description", "ode45 and cvode: the largest internal step (default dt)"}}}}}};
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
