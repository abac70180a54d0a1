#include "engine/load/diagram.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <tuple>

#include "engine/expression.hpp"
#include "engine/names.hpp"
#include "engine/solvers/solver.hpp"

namespace fs = std::filesystem;

namespace blockrun {

Where Diagram::where(const std::string& relative_pointer) const {
  Where w = document ? document->where(pointer + relative_pointer) : Where{};
  if (w.file.empty()) w.file = file;
  return w;
}

// One Where, made where it is returned (two returned objects made the compiler move one, six
// strings, at every block).
Where Diagram::where_of(std::uint32_t node, std::initializer_list<std::string_view> keys) const {
  Where w;
  w.file = document && !document->file.empty() ? document->file : file;
  if (!document) return w;
  for (std::string_view key : keys) {
    const std::optional<std::uint32_t> next = document->child(node, key);
    if (!next) break;
    node = *next;
  }
  if (node < document->nodes.size()) std::tie(w.line, w.column) = document->position(node);
  return w;
}

const DiagramBlock* Diagram::find_block(std::string_view block_name) const {
  if (block_index.size() == blocks.size()) {
    const auto at = block_index.find(block_name);
    return at ? &blocks[*at] : nullptr;
  }
  for (const auto& b : blocks)  // a model built by hand, without the index
    if (b.name == block_name) return &b;
  return nullptr;
}

Json Diagram::params_of(const DiagramBlock& block) const {
  if (block.params_node != JsonDocument::kNoNode && document) return document->json(block.params_node);
  return block.params;
}

const std::string& DiagramBlock::port_name() const {
  if (params.is_object() && params.contains("port") && params["port"].is_string())
    return params["port"].get_ref<const std::string&>();
  return name;
}

std::vector<std::string> Diagram::block_names() const {
  std::vector<std::string> names;
  for (const auto& b : blocks) names.push_back(b.name);
  return names;
}

namespace {

// The format's own top-level keys; the registry's definition sections ("robots") come after
// "parameters".
const std::vector<std::string> kTopKeys = {"blockrun", "$schema", "name", "description", "simulation",
                                           "parameters", "blocks", "links"};
const std::vector<std::string> kSimulationKeys = {"dt", "t_final", "t_start", "seed", "solver", "rtol", "atol", "max_step",
                                                 "zero_crossing", "max_consecutive_events", "algebraic_loops"};
const std::vector<std::string> kBlockKeys = {"name", "type", "params", "sample_time", "comment"};
const std::vector<std::string> kLinkKeys = {"from", "to"};

class Loader {
 public:
  explicit Loader(const Registry& registry) : registry_(registry), top_keys_(kTopKeys) {
    auto at = std::find(top_keys_.begin(), top_keys_.end(), "blocks");
    for (const DefinitionSection& section : registry.definitions()) {
      if (std::find(kTopKeys.begin(), kTopKeys.end(), section.key) != kTopKeys.end())
        throw Error("the definition section '" + section.key + "' is a key of the diagram format itself",
                    {}, "give the section another key");
      at = std::next(top_keys_.insert(at, section.key));
    }
  }

  // The diagram at `pointer` and `node` in `doc` (the document's root for a file).
  std::shared_ptr<Diagram> load(std::shared_ptr<const JsonDocument> doc, const std::string& pointer, std::uint32_t node,
                                const std::string& base_dir, bool top) {
    auto d = std::make_shared<Diagram>();
    d->document = doc;
    d->pointer = pointer;
    d->node = node;
    d->file = doc->file;
    d->base_dir = base_dir;
    if (doc->kind(node) != JsonKind::Object)
      throw Error(std::string("a diagram must be a JSON object, found ") + doc->json(node).type_name(), d->where(),
                  "a diagram looks like {\"blockrun\": 1, \"simulation\": {...}, \"blocks\": [...], \"links\": [...]}");
    // Its settings as JSON; its blocks and links are read in place.
    const Json root = doc->json_without(node, {"blocks", "links"});
    check_keys(*d, root, node, top_keys_, top ? "the diagram" : "the subsystem's diagram");

    if (root.contains("blockrun")) {
      const Json& v = root["blockrun"];
      if (!v.is_number_integer() || v.get<long>() != 1)
        throw Error("unsupported format version " + v.dump(), d->where("/blockrun"),
                    "this blockrun reads format version 1: \"blockrun\": 1");
    } else if (top) {
      throw Error("missing \"blockrun\": 1 (the format version)", d->where());
    }
    d->name = root.contains("name") ? text(*d, root["name"], "name", node)
                                    : fs::path(doc->file).stem().string();
    if (root.contains("description")) d->description = text(*d, root["description"], "description", node);

    if (root.contains("simulation")) {
      if (!top)
        throw Error("a subsystem has no 'simulation' of its own", d->where("/simulation"),
                    "it runs at its parent's dt; remove 'simulation'");
      d->simulation = simulation(*d, root["simulation"]);
    } else if (top) {
      throw Error("missing 'simulation' (with dt and t_final)", d->where(),
                  "add \"simulation\": {\"dt\": 0.001, \"t_final\": 1}");
    }
    if (root.contains("parameters")) {
      if (!root["parameters"].is_object())
        throw Error("'parameters' must be an object of name: value", d->where("/parameters"));
      for (const auto& [name, value] : root["parameters"].items()) check_name(*d, name, "/parameters/" + name, "parameter");
      d->parameters = root["parameters"];
    }
    for (const DefinitionSection& section : registry_.definitions())
      if (root.contains(section.key)) definitions(*d, section, root[section.key]);
    const std::uint32_t blocks = doc->descendant(node, {"blocks"});
    if (blocks == JsonDocument::kNoNode || doc->kind(blocks) != JsonKind::Array)
      throw Error("'blocks' must be an array of blocks", d->where(blocks != JsonDocument::kNoNode ? "/blocks" : ""));
    const std::size_t block_count = doc->size(blocks);
    d->blocks.reserve(block_count);
    d->block_index.reserve(block_count);  // grown once: rehashing 100,000 names moved each several times
    for (std::size_t i = 0; i < block_count; ++i) block(*d, i, doc->element(blocks, i));
    if (const std::uint32_t links = doc->descendant(node, {"links"}); links != JsonDocument::kNoNode) {
      if (doc->kind(links) != JsonKind::Array) throw Error("'links' must be an array of links", d->where("/links"));
      d->links.reserve(doc->size(links));
      for (std::size_t i = 0; i < doc->size(links); ++i) link(*d, doc->element(links, i));
    }
    return d;
  }

  std::shared_ptr<Diagram> load_file(const std::string& path, bool top) {
    const std::string canonical = fs::weakly_canonical(path).string();
    if (std::find(open_.begin(), open_.end(), canonical) != open_.end())
      throw Error("subsystem file includes itself", Where::in_file(path), "a chain of subsystems must end");
    open_.push_back(canonical);
    auto doc = parse_json_file(path);
    auto d = load(doc, "", 0, fs::path(path).parent_path().string(), top);
    open_.pop_back();
    return d;
  }

 private:
  static void check_keys(const Diagram& d, const Json& object, std::uint32_t node,
                         const std::vector<std::string>& allowed, const char* what) {
    for (const auto& [key, value] : object.get_ref<const Json::object_t&>()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      throw Error("unknown key '" + key + "' in " + what, d.where_of(node, {key}), did_you_mean(key, allowed));
    }
  }

  // The string `v`, written as member `key` of the object at `node`.
  static std::string text(const Diagram& d, const Json& v, const char* key, std::uint32_t node) {
    if (!v.is_string())
      throw Error(std::string("'") + key + "' must be a string, found " + v.dump(), d.where_of(node, {key}));
    return v.get<std::string>();
  }

  // A name, checked: at `node` in the document (a block's name), or at `pointer` (a key).
  static void check_name(const Diagram& d, std::string_view name, std::uint32_t node, const char* what) {
    if (is_name(name)) return;
    refuse_name(name, d.where_of(node), what);
  }
  static void check_name(const Diagram& d, std::string_view name, const std::string& pointer, const char* what) {
    if (is_name(name)) return;
    refuse_name(name, d.where(pointer), what);
  }
  static bool is_name(std::string_view name) { return is_block_name(name); }
  [[noreturn]] static void refuse_name(std::string_view name, const Where& where, const char* what) {
    const std::string fixed = as_block_name(name);
    throw Error(what + std::string(" name '") + std::string(name) + "' may use only letters, digits and _", where,
                fixed.empty() ? std::string() : "did you mean '" + fixed + "'?");
  }

  static double time_value(const Diagram& d, const Json& sim, const std::string& key) {
    const Json& v = sim[key];
    const Where w = d.where("/simulation/" + key);
    try {
      if (v.is_number()) return v.get<double>();
      if (v.is_string()) return evaluate_expression(v.get<std::string>());
    } catch (const Error& e) {
      throw e.with_where(w);
    }
    throw Error("simulation." + key + " must be a number, found " + v.dump(), w);
  }

  // simulation.seed: a whole number >= 0 (a JSON integer, or a float with a whole value below 2^64).
  static std::uint64_t seed_value(const Diagram& d, const Json& v) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    const double x = v.is_number() ? v.get<double>() : -1;
    if (v.is_number() && x >= 0 && x == std::floor(x) && x < 18446744073709551616.0) return static_cast<std::uint64_t>(x);
    throw Error("simulation.seed must be a whole number >= 0, found " + v.dump(), d.where("/simulation/seed"),
                "the run's seed for random sources: 0, 1, 2, ... (blockrun --seed S overrides it)");
  }

  static SimulationSettings simulation(const Diagram& d, const Json& sim) {
    if (!sim.is_object()) throw Error("'simulation' must be an object with dt and t_final", d.where("/simulation"));
    const std::uint32_t sim_node = d.document->descendant(d.node, {"simulation"});
    check_keys(d, sim, sim_node, kSimulationKeys, "'simulation'");
    SimulationSettings s;
    for (const char* key : {"dt", "t_final"})
      if (!sim.contains(key))
        throw Error(std::string("missing simulation.") + key, d.where("/simulation"));
    s.dt = time_value(d, sim, "dt");
    s.t_final = time_value(d, sim, "t_final");
    if (sim.contains("t_start")) s.t_start = time_value(d, sim, "t_start");
    if (sim.contains("seed")) s.seed = seed_value(d, sim["seed"]);
    s.solver_where = d.where(sim.contains("solver") ? "/simulation/solver" : "/simulation");
    if (sim.contains("solver")) {
      s.solver = text(d, sim["solver"], "solver", sim_node);
      if (!find_solver(s.solver))
        throw Error("unknown solver '" + s.solver + "'", s.solver_where, did_you_mean(s.solver, solver_names()));
    }
    for (const char* key : {"rtol", "atol", "max_step"}) {
      if (!sim.contains(key)) continue;
      const double v = time_value(d, sim, key);
      if (!(v > 0) || !std::isfinite(v))
        throw Error(std::string("simulation.") + key + " must be a number > 0, found " + sim[key].dump(),
                    d.where(std::string("/simulation/") + key));
      (std::string(key) == "rtol" ? s.rtol : std::string(key) == "atol" ? s.atol : s.max_step) = v;
      if (s.tolerance_where.file.empty()) s.tolerance_where = d.where(std::string("/simulation/") + key);
      const SolverKind::Step step = find_solver(s.solver)->step;
      if (step == SolverKind::Step::None || step == SolverKind::Step::Fixed)
        throw Error(std::string("simulation.") + key + " has no use with the solver '" + s.solver + "'",
                    d.where(std::string("/simulation/") + key),
                    "only the variable-step solvers (" + solver_names(SolverKind::Step::Variable) +
                        ") take rtol, atol and max_step; remove it, or choose one of them");
    }
    if (sim.contains("zero_crossing")) {
      const Json& v = sim["zero_crossing"];
      const Where w = d.where("/simulation/zero_crossing");
      if (!v.is_boolean())
        throw Error("simulation.zero_crossing must be true or false, found " + v.dump(), w,
                    "true (the default under " + solver_names(SolverKind::Step::Variable) +
                        ") locates discontinuities; false steps over them");
      const SolverKind::Step step = find_solver(s.solver)->step;
      if (step != SolverKind::Step::Variable && step != SolverKind::Step::Chosen)
        throw Error("simulation.zero_crossing has no use with the solver '" + s.solver + "'", w,
                    "only the variable-step solvers (" + solver_names(SolverKind::Step::Variable) +
                        ") locate events; with '" + s.solver + "' resets and triggers are tested at grid times: remove it");
      s.zero_crossing = v.get<bool>();
    }
    if (sim.contains("max_consecutive_events")) {
      const Json& v = sim["max_consecutive_events"];
      const double x = v.is_number() ? v.get<double>() : 0;
      if (!v.is_number() || !(x >= 1) || x != std::floor(x) || x > 1e15)
        throw Error("simulation.max_consecutive_events must be a whole number >= 1, found " + v.dump(),
                    d.where("/simulation/max_consecutive_events"),
                    "how many events may follow each other less than 1e-9*max(1, |t|) apart (default 1000)");
      s.max_consecutive_events = static_cast<long>(x);
    }
    if (sim.contains("algebraic_loops")) {
      const Json& v = sim["algebraic_loops"];
      const Where w = d.where("/simulation/algebraic_loops");
      const std::vector<std::string> choices = {"error", "solve"};
      const std::string value = v.is_string() ? v.get<std::string>() : v.dump();
      if (!v.is_string() || std::find(choices.begin(), choices.end(), value) == choices.end()) {
        const std::string near = v.is_string() ? did_you_mean(value, choices) : "";
        throw Error("simulation.algebraic_loops must be \"error\" or \"solve\", found " + v.dump(), w,
                    !near.empty() ? near : "\"error\" (the default) refuses an algebraic loop; \"solve\" solves it by Newton's method");
      }
      s.solve_algebraic_loops = value == "solve";
    }
    if (!(s.dt > 0)) throw Error("simulation.dt must be > 0, found " + sim["dt"].dump(), d.where("/simulation/dt"));
    if (s.t_final < 0)
      throw Error("simulation.t_final must be >= 0, found " + sim["t_final"].dump(), d.where("/simulation/t_final"));
    if (s.t_final < s.t_start)
      throw Error("simulation.t_final (" + sim["t_final"].dump() + ") is before t_start (" +
                      (sim.contains("t_start") ? sim["t_start"].dump() : "0") + ")",
                  d.where("/simulation/t_final"));
    return s;
  }

  void definitions(Diagram& d, const DefinitionSection& section, const Json& entries) {
    const std::string key_pointer = "/" + section.key;
    if (!entries.is_object())
      throw Error("'" + section.key + "' must be an object of name: " + section.entry + " (an inline " + section.entry +
                      " or a file path)",
                  d.where(key_pointer));
    for (const auto& [name, value] : entries.items()) {
      const std::string pointer = pointer_join(key_pointer, name);
      check_name(d, name, pointer, section.entry.c_str());
      const std::uint32_t entry_node = d.document->descendant(d.node, {section.key, name});
      d.definitions.push_back(std::make_shared<const Definition>(
          read_definition(section, name, value, d.base_dir, d.where_of(entry_node),
                          [&](const std::string& key) { return d.where_of(entry_node, {key}); })));
    }
  }

  // The string at node `value`, written as member `key` of the object at `node` (a view of the
  // document's text).
  static std::string_view string_at(const Diagram& d, std::uint32_t value, const char* key, std::uint32_t node) {
    const JsonDocument& doc = *d.document;
    if (doc.kind(value) != JsonKind::String)
      throw Error(std::string("'") + key + "' must be a string, found " + doc.json(value).dump(), d.where_of(node, {key}));
    return doc.string(value);
  }
  // A member's key is `word`, one of the format's: compared inline, its length known.
  template <std::size_t N>
  static bool is_key(std::string_view key, const char (&word)[N]) {
    return key.size() == N - 1 && std::memcmp(key.data(), word, N - 1) == 0;
  }

  void block(Diagram& d, std::size_t index, std::uint32_t node) {
    const JsonDocument& doc = *d.document;
    if (doc.kind(node) != JsonKind::Object)
      throw Error("a block must be an object with name, type and params", d.where_of(node));
    // One pass over the members: each known key taken, the first unknown one refused, naming the
    // block when it has a name.
    constexpr std::uint32_t none = JsonDocument::kNoNode;
    std::uint32_t name = none, type = none, params = none, sample_time = none, comment = none;
    for (std::size_t place = 0; place < doc.size(node); ++place) {
      const std::uint32_t member = doc.element(node, place);
      const std::string_view key = doc.key(member);
      if (is_key(key, "name")) name = member;
      else if (is_key(key, "type")) type = member;
      else if (is_key(key, "params")) params = member;
      else if (is_key(key, "sample_time")) sample_time = member;
      else if (is_key(key, "comment")) comment = member;
      else refuse_block_key(d, node, std::string(key));
    }
    if (name == none) throw Error("block without a 'name'", d.where_of(node));
    if (type == none) throw Error("block without a 'type'", d.where_of(node));
    const std::string_view block_name = string_at(d, name, "name", node);
    check_name(d, block_name, name, "block");
    if (const std::optional<std::size_t> other = d.block_index.insert_new(block_name, d.blocks.size())) {
      const Where first = d.where_of(d.blocks[*other].node);
      throw Error("duplicate block name '" + std::string(block_name) + "' (also at line " + std::to_string(first.line) + ")",
                  d.where_of(node, {"name"}), "block names must be unique within a diagram");
    }
    // Made in place, as the index already says it is (a refusal below discards the whole diagram).
    DiagramBlock& m = d.blocks.emplace_back();
    m.node = node;
    m.name = block_name;
    m.type = string_at(d, type, "type", node);
    const BlockInfo* info = registry_.find(m.type);
    if (!info) {
      Where w = d.where_of(node, {"type"});
      w.block = m.name;
      throw Error("unknown block type '" + m.type + "'", w, registry_.unknown_type_hint(m.type));
    }
    if (comment != none) m.comment = string_at(d, comment, "comment", node);
    const std::uint32_t diagram = params != none ? doc.descendant(params, {"diagram"}) : none;
    const bool subsystem_diagram_inline =
        info->role == StructureRole::Subsystem && diagram != none && doc.kind(diagram) == JsonKind::Object;
    // Read as JSON by the compiler: the structure blocks' params. The others' are read from the
    // document where they are (resolve_params), without a JSON copy of each block's.
    if (params != none && info->role == StructureRole::None) m.params_node = params;
    else if (params != none) m.params = subsystem_diagram_inline ? doc.json_without(params, {"diagram"}) : doc.json(params);
    if (sample_time != none) m.sample_time = doc.json(sample_time);
    if (params != none) add_names_used(doc, params, m.names_used);
    if (sample_time != none) add_names_used(doc, sample_time, m.names_used);
    if (info->role == StructureRole::Subsystem) m.subsystem = subsystem(d, m, pointer_join("/blocks", index));
  }

  // The NAMEs of the $NAMEs in a value as written (strings; inside arrays and objects too).
  static void add_names_used(const JsonDocument& doc, std::uint32_t node, std::vector<std::string>& names) {
    if (doc.kind(node) == JsonKind::String) {
      const std::string_view text = doc.string(node);
      if (text.find('$') == std::string::npos) return;  // most strings: a file, a choice, a label
      for (std::string& name : dollar_names(std::string(text)))
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
    } else {
      for (std::size_t i = 0; i < doc.size(node); ++i) add_names_used(doc, doc.element(node, i), names);
    }
  }

  [[noreturn]] static void refuse_block_key(const Diagram& d, std::uint32_t node, const std::string& key) {
    const Error e("unknown key '" + key + "' in a block", d.where_of(node, {key}), did_you_mean(key, kBlockKeys));
    const JsonDocument& doc = *d.document;
    const std::uint32_t name = doc.descendant(node, {"name"});
    const std::uint32_t type = doc.descendant(node, {"type"});
    const auto is_string = [&](std::uint32_t n) { return n != JsonDocument::kNoNode && doc.kind(n) == JsonKind::String; };
    if (is_string(name)) throw e.with_block(std::string(doc.string(name)), is_string(type) ? std::string(doc.string(type)) : "");
    throw e;
  }

  // A Subsystem's diagram: a file, or inline in its params (the block at `pointer` in d).
  std::shared_ptr<const Diagram> subsystem(const Diagram& d, const DiagramBlock& m, const std::string& pointer) {
    Where w = d.where_of(m.node, {"params"});
    w.block = m.name;
    w.type = m.type;
    const JsonDocument& doc = *d.document;
    const std::uint32_t diagram = doc.descendant(m.node, {"params", "diagram"});
    if (diagram == JsonDocument::kNoNode)
      throw Error("missing parameter 'diagram' (a path or an inline diagram object)", w);
    try {
      if (doc.kind(diagram) == JsonKind::String) {
        const std::string path = (fs::path(d.base_dir) / std::string(doc.string(diagram))).lexically_normal().string();
        if (!fs::exists(path)) throw Error("subsystem file not found: " + path, d.where_of(diagram));
        return load_file(path, false);
      }
      if (doc.kind(diagram) == JsonKind::Object)
        return load(d.document, d.pointer + pointer + "/params/diagram", diagram, d.base_dir, false);
    } catch (const Error& e) {
      throw e.with_block(m.name, m.type);
    }
    w.parameter = "diagram";
    throw Error("'diagram' must be a path or an inline diagram object", w);
  }

  // The link end at `node`, into p (made in place: a PortRef is mostly its text).
  static void port_ref(const Diagram& d, std::uint32_t node, PortRef& p) {
    const JsonDocument& doc = *d.document;
    if (doc.kind(node) != JsonKind::String)
      throw Error("a link end must be a string \"block\" or \"block.port\", found " + doc.json(node).dump(), d.where_of(node));
    p.text = doc.string(node);
    p.node = node;
    const auto dot = p.text.find('.');
    p.block_length = static_cast<std::uint32_t>(std::min(dot, p.text.size()));
    if (p.block().empty() || (dot != std::string::npos && p.port().empty()))
      throw Error("malformed link end \"" + p.text + "\"", d.where_of(node), "write \"block\" or \"block.port\"");
    const std::optional<std::size_t> block = d.block_index.find(p.block());
    if (!block)
      throw Error("link names an unknown block '" + std::string(p.block()) + "'", d.where_of(node),
                  did_you_mean(p.block(), d.block_names()));
    p.block_index = *block;
  }

  static void link(Diagram& d, std::uint32_t node) {
    const JsonDocument& doc = *d.document;
    if (doc.kind(node) != JsonKind::Object)
      throw Error("a link must be an object {\"from\": ..., \"to\": ...}", d.where_of(node));
    std::uint32_t from = JsonDocument::kNoNode, to = JsonDocument::kNoNode;
    for (std::size_t place = 0; place < doc.size(node); ++place) {
      const std::uint32_t member = doc.element(node, place);
      const std::string_view key = doc.key(member);
      if (is_key(key, "from")) from = member;
      else if (is_key(key, "to")) to = member;
      else throw Error("unknown key '" + std::string(key) + "' in a link", d.where_of(member), did_you_mean(std::string(key), kLinkKeys));
    }
    if (from == JsonDocument::kNoNode || to == JsonDocument::kNoNode) throw Error("a link needs 'from' and 'to'", d.where_of(node));
    // Made in place (a link is some 150 bytes); a refusal below discards the whole diagram.
    DiagramLink& m = d.links.emplace_back();
    m.node = node;
    port_ref(d, from, m.from);
    if (doc.kind(to) == JsonKind::Array) {
      if (doc.size(to) == 0) throw Error("a link's 'to' is empty", d.where_of(to));
      m.to.reserve(doc.size(to));
      for (std::size_t i = 0; i < doc.size(to); ++i) port_ref(d, doc.element(to, i), m.to.emplace_back());
    } else {
      port_ref(d, to, m.to.emplace_back());
    }
  }

  const Registry& registry_;
  std::vector<std::string> top_keys_;  // the format's keys and the registry's definition sections
  std::vector<std::string> open_;
};

}  // namespace

Definition read_definition(const DefinitionSection& section, const std::string& name, const Json& value,
                           const std::string& base_dir, const Where& where,
                           const std::function<Where(const std::string& key)>& member_where) {
  Definition def;
  def.section = section.key;
  def.entry = section.entry;
  def.name = name;
  const auto absolute = [](const fs::path& folder, const std::string& path) {
    return (folder / path).lexically_normal().string();
  };
  // Members holding paths, against the folder of the file they are written in.
  const auto resolve_paths = [&](const fs::path& folder) {
    for (const std::string& member : section.path_members)
      if (def.value.is_object() && def.value.contains(member) && def.value[member].is_string())
        def.value[member] = absolute(folder, def.value[member].get<std::string>());
  };
  const auto own_format = [&](const std::string& path) -> const std::string* {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& [extension, member] : section.file_formats)
      if (ext == extension) return &member;
    return nullptr;
  };
  if (value.is_string()) {
    const std::string path = absolute(base_dir, value.get<std::string>());
    def.source = path;
    if (const std::string* member = own_format(path)) {  // read by the section's library
      def.value = Json{{*member, path}};
      def.written[*member] = where;
      return def;
    }
    std::shared_ptr<const JsonDocument> doc;
    try {
      doc = parse_json_file(path);
    } catch (const Error& e) {
      Where w = where;
      w.field = section.entry + " '" + name + "'";
      throw Error(e.message() + ": " + path, w, e.hint());
    }
    def.value = doc->json();
    resolve_paths(fs::path(path).parent_path());
    if (doc->kind(0) == JsonKind::Object)
      for (std::size_t i = 0; i < doc->size(0); ++i) {
        const std::uint32_t member = doc->element(0, i);
        def.written[std::string(doc->key(member))] = doc->where_of(member);
      }
    return def;
  }
  if (!value.is_object())
    throw Error(section.entry + " '" + name + "' must be an object or the path of a " + section.entry + " file", where);
  def.value = value;
  resolve_paths(base_dir);
  def.source = where.file + (where.line ? ":" + std::to_string(where.line) : "") + " (" + section.key + "." + name + ")";
  for (const auto& [key, member] : value.items()) def.written[key] = member_where(key);
  return def;
}

std::shared_ptr<const Diagram> load_diagram(const std::string& path, const Registry& registry) {
  Loader loader(registry);
  return loader.load_file(path, true);
}

std::shared_ptr<const Diagram> load_diagram_text(const std::string& text, const std::string& file,
                                                      const Registry& registry) {
  Loader loader(registry);
  const std::shared_ptr<const JsonDocument> doc = parse_json_text(text, file);
  return loader.load(doc, "", 0, fs::path(file).parent_path().string(), true);
}

}  // namespace blockrun
