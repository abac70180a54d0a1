#include "engine/run/op_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_map>

#include "engine/compile/input_points.hpp"
#include "engine/io/text_file.hpp"
#include "engine/load/json_source.hpp"

namespace blockrun {

std::string op_name(const ProgramBlock& block) {
  std::string name = block.path;
  std::replace(name.begin(), name.end(), '/', '.');
  return name;
}

long grid_step(const Program& program, double t, const Where& where) {
  const double dt = program.dt();
  const double steps = std::round((t - program.t_start()) / dt);
  if (!std::isfinite(t) || steps < 0 || steps > static_cast<double>(program.steps()))
    throw Error("t = " + number_text(t) + " is outside the run's times " + number_text(program.t_start()) + " .. " +
                    number_text(program.t_final()),
                where, "give a grid time t_start + k*dt between them");
  const long k = static_cast<long>(steps);
  if (std::abs(program.time(k) - t) <= 1e-9 * dt) return k;
  const long below = t < program.time(k) ? k - 1 : k, above = below + 1;
  // Each as the shortest text that is accepted for it (0.7, not 0.7000000000000001).
  const auto shortest = [&](double grid) {
    char text[32];
    for (int digits = 1; digits <= 17; ++digits) {
      std::snprintf(text, sizeof text, "%.*g", digits, grid);
      if (std::abs(std::strtod(text, nullptr) - grid) <= 1e-9 * dt) break;
    }
    return std::string(text);
  };
  std::vector<std::string> nearest;
  if (below >= 0) nearest.push_back(shortest(program.time(below)));
  if (above <= program.steps()) nearest.push_back(shortest(program.time(above)));
  throw Error("t = " + number_text(t) + " is not a grid time (t_start + k*dt, dt = " + number_text(dt) + ")", where,
              "the nearest grid times are " + join(nearest, " and "));
}

std::string op_json(const Simulator& simulator, const OperatingPoint& op) {
  const auto& blocks = simulator.program().blocks();
  std::string text = "{\n  \"blockrun_op\": 1,\n  \"t\": " + Json(op.t).dump() + ",\n  \"states\": {";
  bool first = true;
  for (std::size_t b = 0; b < blocks.size() && b < op.states.size(); ++b) {
    if (op.states[b].empty()) continue;
    // nlohmann writes a double in the fewest digits that read back to it (at most 17).
    text += std::string(first ? "" : ",") + "\n    " + Json(op_name(blocks[b])).dump() + ": " + Json(op.states[b]).dump();
    first = false;
  }
  text += first ? "}\n}\n" : "\n  }\n}\n";
  return text;
}

std::filesystem::path write_op_file(const std::filesystem::path& dir, const Simulator& simulator, const OperatingPoint& op) {
  const std::filesystem::path file = dir / "op.json";
  const std::string text = op_json(simulator, op);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  write_text_file(file, text, "the operating point");
  return file;
}

OperatingPoint read_op_file(const std::string& file, const Simulator& simulator) {
  const auto doc = parse_json_file(file);
  const Program& program = simulator.program();
  const auto& blocks = program.blocks();
  const auto at = [&](std::uint32_t node) { return doc->where_of(node); };
  const Json root = doc->json();
  if (!root.is_object())
    throw Error("an operating point is a JSON object", at(0), "{\"blockrun_op\": 1, \"t\": T, \"states\": {...}}, as --save-op writes it");
  for (std::size_t i = 0; i < doc->size(0); ++i) {
    const std::uint32_t node = doc->element(0, i);
    const std::string key(doc->key(node));
    if (key == "blockrun_op" || key == "t" || key == "states" || key == "inputs") continue;  // inputs: read_op_inputs
    throw Error("unknown key '" + key + "' in an operating point", at(node),
                did_you_mean(key, {"blockrun_op", "t", "states", "inputs"}));
  }
  const std::uint32_t version = doc->descendant(0, {"blockrun_op"});
  if (version == JsonDocument::kNoNode)
    throw Error("no \"blockrun_op\": this is not an operating point", at(0), "blockrun DIAGRAM --save-op T --out DIR writes DIR/op.json");
  if (root["blockrun_op"] != Json(1))
    throw Error("\"blockrun_op\" is " + root["blockrun_op"].dump() + ", but this blockrun reads version 1", at(version));
  const std::uint32_t t_node = doc->descendant(0, {"t"});
  if (t_node == JsonDocument::kNoNode) throw Error("no \"t\": the grid time of the operating point", at(0));
  if (!root["t"].is_number()) throw Error("\"t\" is " + root["t"].dump() + ", not a number", at(t_node));
  OperatingPoint op;
  op.t = root["t"].get<double>();
  op.step = grid_step(program, op.t, at(t_node));
  op.t = program.time(op.step);
  const std::uint32_t states_node = doc->descendant(0, {"states"});
  if (states_node == JsonDocument::kNoNode) throw Error("no \"states\"", at(0), "\"states\": {\"<block path>\": [values], ...}");
  const Json& states = root["states"];
  if (!states.is_object()) throw Error("\"states\" is not an object", at(states_node), "\"states\": {\"<block path>\": [values], ...}");
  std::unordered_map<std::string, int> by_name;
  std::vector<std::string> with_state;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    by_name.emplace(op_name(blocks[b]), static_cast<int>(b));
    if (simulator.state_size(static_cast<int>(b)) > 0) with_state.push_back(op_name(blocks[b]));
  }
  op.states.resize(blocks.size());
  for (std::size_t i = 0; i < doc->size(states_node); ++i) {
    const std::uint32_t node = doc->element(states_node, i);
    const std::string name(doc->key(node));
    const auto found = by_name.find(name);
    if (found == by_name.end())
      throw Error("no block '" + name + "' in the diagram", at(node), did_you_mean(name, with_state));
    const int b = found->second;
    const int size = simulator.state_size(b);
    const ProgramBlock& pb = blocks[static_cast<std::size_t>(b)];
    if (size == 0) throw Error("'" + name + "' (" + pb.type + ") has no state", at(node), did_you_mean(name, with_state));
    const Json& values = states[name];
    if (!values.is_array())
      throw Error("the state of '" + name + "' is " + values.dump() + ", not an array of numbers", at(node));
    if (static_cast<int>(values.size()) != size)
      throw Error("the state of '" + name + "' (" + pb.type + ") has " + std::to_string(values.size()) + " value" +
                      (values.size() == 1 ? "" : "s") + ", but the block's is " + std::to_string(size),
                  at(node), "save the operating point again with this diagram (--save-op)");
    std::vector<double>& state = op.states[static_cast<std::size_t>(b)];
    for (std::size_t j = 0; j < values.size(); ++j) {
      if (!values[j].is_number())
        throw Error("value " + std::to_string(j + 1) + " of the state of '" + name + "' is " + values[j].dump() + ", not a number",
                    at(doc->element(node, j)));
      state.push_back(values[j].get<double>());
    }
  }
  simulator.check_restart_step(op.step, at(t_node));
  return op;
}

std::vector<OpInput> read_op_inputs(const std::string& file) {
  const auto doc = parse_json_file(file);
  std::vector<OpInput> inputs;
  if (doc->kind(0) != JsonKind::Object) return inputs;  // read_op_file refuses it
  const std::uint32_t inputs_node = doc->descendant(0, {"inputs"});
  if (inputs_node == JsonDocument::kNoNode) return inputs;
  const auto at = [&](std::uint32_t node) { return doc->where_of(node); };
  const Json all = doc->json(inputs_node);
  if (!all.is_object())
    throw Error("\"inputs\" is not an object", at(inputs_node), "\"inputs\": {\"BLOCK.PORT\": [values], ...}, as trim writes it");
  for (std::size_t i = 0; i < doc->size(inputs_node); ++i) {
    const std::uint32_t node = doc->element(inputs_node, i);
    OpInput input;
    input.point = std::string(doc->key(node));
    input.where = at(node);
    const Json& values = all[input.point];
    if (!values.is_array())
      throw Error("the input '" + input.point + "' is " + values.dump() + ", not an array of numbers", input.where);
    for (std::size_t j = 0; j < values.size(); ++j) {
      if (!values[j].is_number())
        throw Error("value " + std::to_string(j + 1) + " of the input '" + input.point + "' is " + values[j].dump() +
                        ", not a number",
                    at(doc->element(node, j)));
      input.values.push_back(values[j].get<double>());
    }
    inputs.push_back(std::move(input));
  }
  return inputs;
}

void add_op_input_points(CompileOptions& options, const std::vector<OpInput>& inputs) {
  for (const OpInput& input : inputs) options.file_input_points.emplace_back(input.point, input.where);
}

void apply_op_inputs(Program& program, const std::vector<OpInput>& inputs) {
  for (const OpInput& input : inputs) {
    const SignalPoint point = find_signal_point(program, input.point, input.where);
    InputPoint* block = find_input_point(program, point);
    if (!block) throw Error("the input '" + input.point + "' was not compiled in as an input point", input.where);
    const auto count = static_cast<std::size_t>(block->element_count());
    if (input.values.size() != count)
      throw Error("the input '" + point.name + "' has " + std::to_string(input.values.size()) + " value" +
                      (input.values.size() == 1 ? "" : "s") + ", but the signal has " + std::to_string(count) + " element" +
                      (count == 1 ? "" : "s"),
                  input.where, "one value per element of the signal, as blockrun trim --out writes them");
    block->du() = input.values;
  }
}

}  // namespace blockrun
