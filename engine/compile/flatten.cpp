#include "engine/compile/flatten.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <span>
#include <string_view>
#include <unordered_map>

#include "engine/compile/enabled.hpp"
#include "engine/compile/state_port.hpp"
#include "engine/compile/resolve.hpp"
#include "engine/compile/sample_time.hpp"
#include "engine/compile/parameter_scope.hpp"

namespace blockrun {

namespace {

class Flattener {
 public:
  Flattener(const Registry& registry, const CompileOptions& options, double dt)
      : registry_(registry), options_(options), dt_(dt) {}

  FlatDiagram run(const Diagram& diagram) {
    flat_.blocks.reserve(blocks_within(diagram));  // grown once: a FlatBlock is some 350 bytes
    instantiate(diagram, "", -1, -1, std::nullopt, nullptr);
    for (std::size_t i = 0; i < instances_.size(); ++i) connect(static_cast<int>(i));
    return std::move(flat_);
  }

  // The same walk, resolving every real block's parameters and sample time but constructing
  // none and following no link (what was checked when the diagram was compiled stays checked).
  // With `changed`, only the blocks whose parameters or sample time may depend on those top-level
  // parameters: every other one is what it was (see resolve_blocks).
  std::vector<ResolvedBlock> resolve(const Diagram& diagram, const std::set<std::string>* changed) {
    std::vector<ResolvedBlock> resolved;
    resolved_ = &resolved;
    changed_ = changed;
    instantiate(diagram, "", -1, -1, std::nullopt, nullptr);
    return resolved;
  }

 private:
  enum class Kind { Real, Subsystem, Inport, Outport };
  // An input's source within its instance: a block there (index) and its output port.
  struct Feed {
    int block = -1;
    int port = 0;
    const PortRef* from = nullptr;  // the link's ends as written, for messages
    const PortRef* to = nullptr;
  };
  // A block of one subsystem instance as the links see it: its port names, and what it is.
  struct Local {
    Kind kind = Kind::Real;
    int flat = -1;         // Real: index into flat_.blocks
    int child = -1;        // Subsystem: its instance
    int port_number = -1;  // Inport / Outport: the port's position on the subsystem
    int gate = -1;             // an enabled or triggered Subsystem: its gate (flat), fed by its last inputs
    int gate_inputs = 0;       // how many: enable; trigger; or trigger and enable
    std::vector<int> held;     // an enabled Subsystem: its HeldOutports (flat), one per output
    std::vector<int> state_ports;  // Real: per output, its StatePort (flat) or -1; empty: none
    // Its inputs (names and feeds, filled by the instance's links) and its outputs' names, in the
    // Flattener's inputs_ and outputs_: two lists for every block rather than three per block.
    std::uint32_t first_input = 0, input_count = 0;
    std::uint32_t first_output = 0, output_count = 0;
    const Diagram* diagram = nullptr;
    const DiagramBlock* written = nullptr;  // the block as the diagram writes it
    std::string path;
    // Where the block is written, for messages (made when needed: a Where is a dozen strings).
    Where where() const { return block_where(*diagram, *written, path); }
  };
  // One instance of a diagram: the top level, or a subsystem where it is used.
  struct Instance {
    const Diagram* diagram = nullptr;
    std::string prefix;
    int parent = -1;
    int index_in_parent = -1;  // this subsystem's block in the parent instance
    std::unique_ptr<ParameterScope> scope;
    ResolveContext context;  // its real blocks' parameters are resolved in it (set_context)
    std::vector<Local> blocks;           // as diagram->blocks lists them
    std::vector<int> inports, outports;  // the Inport / Outport blocks, in port order
    std::set<std::string> port_names[2];  // the names the Inports [0] and Outports [1] give
    // resolve() with changed names: the parameters of this instance whose values may differ from
    // the last resolve's, unless `all_changed` (then every block is resolved).
    std::set<std::string> changed;
    bool all_changed = true;
  };

  // A Local's port names (which outlive the flattening: a block's own, a port block's, or
  // literals) and its inputs' feeds, beside its names.
  std::span<const std::string_view> inputs(const Local& l) const {
    return {input_names_.data() + l.first_input, l.input_count};
  }
  std::span<const std::string_view> outputs(const Local& l) const {
    return {output_names_.data() + l.first_output, l.output_count};
  }
  std::span<Feed> feeds(const Local& l) { return {feeds_.data() + l.first_input, l.input_count}; }
  std::span<const Feed> feeds(const Local& l) const { return {feeds_.data() + l.first_input, l.input_count}; }
  // Appends a port; each Local's ports are appended together, so they stay consecutive.
  void add_input(Local& l, std::string_view name) {
    if (l.input_count == 0) l.first_input = static_cast<std::uint32_t>(input_names_.size());
    input_names_.push_back(name);
    feeds_.emplace_back();
    ++l.input_count;
  }
  void add_output(Local& l, std::string_view name) {
    if (l.output_count == 0) l.first_output = static_cast<std::uint32_t>(output_names_.size());
    output_names_.push_back(name);
    ++l.output_count;
  }

  // Every block of the diagram and of its subsystems' diagrams, each time it is used: at least
  // the flat diagram's size (the engine's own blocks aside).
  static std::size_t blocks_within(const Diagram& diagram) {
    std::size_t n = diagram.blocks.size();
    for (const DiagramBlock& b : diagram.blocks)
      if (b.subsystem) n += blocks_within(*b.subsystem);
    return n;
  }

  static std::string path_of(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : prefix + "/" + name;
  }

  static Where block_where(const Diagram& diagram, const DiagramBlock& b, const std::string& path) {
    Where w = diagram.where_of(b.node);
    w.block = path;
    w.type = b.type;
    return w;
  }

  void instantiate(const Diagram& diagram, const std::string& prefix, int parent, int index_in_parent,
                   std::optional<SampleTime> inherited, const Json* passed) {
    const int index = static_cast<int>(instances_.size());
    instances_.emplace_back();
    {
      Instance& inst = instances_.back();
      inst.diagram = &diagram;
      inst.prefix = prefix;
      inst.parent = parent;
      inst.index_in_parent = index_in_parent;
      inst.blocks.reserve(diagram.blocks.size());
      inst.scope = std::make_unique<ParameterScope>();
      for (const auto& [name, value] : diagram.parameters.items()) {
        Where w = diagram.where("/parameters/" + name);
        w.field = "parameter '" + name + "'";
        inst.scope->declare(name, value, w);
      }
      if (parent < 0) apply_overrides(inst);
      if (passed) pass_down(inst, *passed);
      inst.scope->check_references();
      set_context(inst, index);
      if (resolved_) {
        if (parent < 0 && changed_) {
          inst.all_changed = false;
          inst.changed = *changed_;
        } else if (parent >= 0) {
          inst.all_changed = pass_changed_.all;
          inst.changed = std::move(pass_changed_.names);
        }
        if (!inst.all_changed) close_over_parameters(diagram, inst.changed);
      }
      if (!resolved_)
        for (const auto& definition : diagram.definitions)
        if (const DefinitionSection* section = registry_.find_definitions(definition->section); section && section->check)
          section->check(*definition);
    }

    for (const DiagramBlock& b : diagram.blocks) {
      const BlockInfo& info = registry_.get(b.type);
      if (resolved_ && info.role == StructureRole::None && !may_change(b, instances_[index])) {
        Local local;  // depends on no changed parameter: as it was, its place kept (the flat indices are compile's)
        local.kind = Kind::Real;
        local.flat = static_cast<int>(flat_.blocks.size());
        flat_.blocks.emplace_back();
        instances_[index].blocks.push_back(std::move(local));
        continue;
      }
      Local local;
      local.diagram = &diagram;
      local.written = &b;
      local.path = path_of(prefix, b.name);
      const std::string& path = local.path;
      std::optional<SampleTime> sample = inherited;
      if (b.sample_time) {
        refuse_in_triggered(diagram, b, path, nullptr);
        Where w = diagram.where_of(b.node, {"sample_time"});
        w.block = path;
        w.type = b.type;
        w.field = "sample_time";
        sample = sample_time_in_steps(*b.sample_time, *instances_[index].scope, dt_, w);
      }

      switch (info.role) {
        case StructureRole::Subsystem:
          subsystem(diagram, b, index, path, sample, info, local);
          break;
        case StructureRole::Inport:
        case StructureRole::Outport:
          port_block(diagram, b, index, path, info, local);
          break;
        case StructureRole::None:
          real_block(diagram, b, index, path, sample, info, local);
          break;
      }
      instances_[index].blocks.push_back(std::move(local));
    }

    if (!resolved_)
      for (const DiagramLink& link : diagram.links) add_link(index, link);
  }

  // What resolving the parameters of the instance's blocks reads: its scope, its diagram's
  // definitions (outwards), folder and document.
  void set_context(Instance& inst, int index) {
    ResolveContext& context = inst.context;
    context.scope = inst.scope.get();
    context.base_dir = inst.diagram->base_dir;
    context.definition = [this, index](const ParamSpec& spec, const std::string& name) {
      return find_definition(index, spec, name);
    };
    context.position = [doc = inst.diagram->document.get()](std::uint32_t block_node, const std::string& param) {
      const std::uint32_t node = doc ? doc->descendant(block_node, {"params", param}) : JsonDocument::kNoNode;
      if (node == JsonDocument::kNoNode) return std::pair<int, int>{0, 0};
      return doc->position(node);
    };
  }

  void subsystem(const Diagram& diagram, const DiagramBlock& b, int index, const std::string& path,
                 std::optional<SampleTime> sample, const BlockInfo& info, Local& local) {
    check_param_names(info, b, diagram, path);
    const Json passed_values = b.params.value("parameters", Json::object());
    if (!passed_values.is_object()) {
      Where w = diagram.where_of(b.node, {"params", "parameters"});
      w.block = path;
      w.parameter = "parameters";
      throw Error("'parameters' must be an object of name: value", w);
    }
    Json evaluated = Json::object();
    for (const auto& [name, value] : passed_values.items()) {
      Where w = diagram.where_of(b.node, {"params", "parameters", name});
      w.block = path;
      w.type = b.type;
      w.parameter = "parameters." + name;
      try {
        evaluated[name] = instances_[index].scope->evaluate(value, w);
      } catch (const Error& e) {
        throw e.with_where(w);
      }
    }
    local.kind = Kind::Subsystem;
    local.child = static_cast<int>(instances_.size());
    pass_origin_ = {&diagram, path, &b};
    if (resolved_) {
      // Its diagram's parameters that take a changed value; all of them when its sample time,
      // which its blocks inherit, may have changed.
      const Instance& inst = instances_[index];
      pass_changed_ = {};
      pass_changed_.all = inst.all_changed || (b.sample_time && mentions(*b.sample_time, inst.changed));
      if (!pass_changed_.all)
        for (const auto& [name, value] : passed_values.items())
          if (mentions(value, inst.changed)) pass_changed_.names.insert(name);
    }
    const std::optional<bool> reset = enabled_subsystem(diagram, b, path);
    const std::optional<Crossing> trigger = triggered_subsystem(diagram, b, path, reset.has_value());
    const bool grouped = reset || trigger;
    const int group = grouped ? static_cast<int>(flat_.groups.size()) : -1;
    if (grouped) {
      // The gate opens the group: its blocks follow it in the flat list, the HeldOutports close it.
      flat_.groups.push_back({static_cast<int>(flat_.blocks.size()), 0, group_, reset.value_or(false), trigger,
                              reset.has_value()});
      std::unique_ptr<Block> gate;
      if (trigger) gate = std::make_unique<TriggerGate>(Params(path, b.type, local.where()), *trigger, reset.has_value());
      else gate = std::make_unique<EnableGate>(Params(path, b.type, local.where()));
      local.gate_inputs = gate->input_count();
      local.gate = engine_block(std::move(gate), path, b.type, sample);
    }
    const int enclosing = group_;
    if (group >= 0) group_ = group;
    instantiate(*b.subsystem, path, index, static_cast<int>(instances_[index].blocks.size()), sample, &evaluated);
    group_ = enclosing;
    const Instance& child = instances_[local.child];
    for (int in : child.inports) add_input(local, child.blocks[in].written->port_name());
    for (int out : child.outports) add_output(local, child.blocks[out].written->port_name());
    if (group < 0) return;
    for (int out : child.outports) {
      const Local& port = child.blocks[out];
      local.held.push_back(engine_block(std::make_unique<HeldOutport>(Params(port.path, "Outport", port.where())), port.path,
                                        "Outport", sample));
    }
    flat_.groups[group].end = static_cast<int>(flat_.blocks.size());
    // The gate's ports after the Inports': trigger, then enable (engine/compile/enabled.hpp).
    std::vector<const char*> gate_ports;
    if (trigger) gate_ports.push_back("trigger");
    if (reset) gate_ports.push_back("enable");
    for (const char* name : gate_ports) {
      for (int in : child.inports)
        if (child.blocks[in].written->port_name() == name)
          throw Error(std::string("the Inport names its port '") + name + "', which the " +
                          (trigger ? "triggered" : "enabled") + " subsystem's " + name + " port takes",
                      child.blocks[in].where(), "give the Inport another \"port\" name");
      add_input(local, name);
    }
  }

  // A Subsystem's `trigger` ("rising", "falling" or "either": a triggered subsystem,
  // docs/diagram-format.md#events), read as written: none for a subsystem that is not triggered.
  // `on_enable` has no use beside it (the blocks inside run only at trigger events).
  static std::optional<Crossing> triggered_subsystem(const Diagram& diagram, const DiagramBlock& b, const std::string& path,
                                                     bool enabled) {
    const Json& params = b.params;
    if (!params.is_object() || !params.contains("trigger")) return std::nullopt;
    Where w = diagram.where_of(b.node, {"params", "trigger"});
    w.block = path;
    w.type = b.type;
    w.parameter = "trigger";
    const std::vector<std::string> choices = {"rising", "falling", "either"};
    const Json& v = params["trigger"];
    if (!v.is_string())
      throw Error("expected one of: rising, falling, either; found " + v.dump(), w,
                  "\"trigger\": \"rising\" runs the subsystem at each rising edge of its input port 'trigger'");
    const std::string text = v.get<std::string>();
    if (std::find(choices.begin(), choices.end(), text) == choices.end())
      throw Error("'" + text + "' is not a choice (rising, falling, either)", w, did_you_mean(text, choices));
    if (enabled && params.contains("on_enable")) {
      Where on = diagram.where_of(b.node, {"params", "on_enable"});
      on.block = path;
      on.type = b.type;
      on.parameter = "on_enable";
      throw Error("'on_enable' has no use in a triggered subsystem: its blocks run only at trigger events, while "
                  "enable > 0",
                  on, "remove 'on_enable'");
    }
    return text == "rising" ? Crossing::Rising : text == "falling" ? Crossing::Falling : Crossing::Either;
  }

  // The innermost triggered subsystem being instantiated (FlatDiagram::groups), or -1.
  int triggered_group() const {
    for (int g = group_; g >= 0; g = flat_.groups[g].parent)
      if (flat_.groups[g].trigger) return g;
    return -1;
  }

  // Blocks inside a triggered subsystem run only at its trigger events (docs/diagram-format.md#events):
  // none may have a sample_time of its own or continuous state.
  void refuse_in_triggered(const Diagram& diagram, const DiagramBlock& b, const std::string& path, const Block* block) const {
    const int g = triggered_group();
    if (g < 0) return;
    const std::string& subsystem = flat_.blocks[flat_.groups[g].gate].path;
    if (b.sample_time && !block) {
      Where w = diagram.where_of(b.node, {"sample_time"});
      w.block = path;
      w.type = b.type;
      w.field = "sample_time";
      throw Error("has a sample_time of its own inside the triggered subsystem '" + subsystem +
                      "', whose blocks run only at its trigger events",
                  w, "remove its sample_time (a sample_time on the triggered subsystem itself says when its trigger is tested)");
    }
    if (block && block->has_continuous_state())
      throw Error("has continuous state inside the triggered subsystem '" + subsystem +
                      "', whose blocks run only at its trigger events, so nothing there can be integrated",
                  block_where(diagram, b, path),
                  "use a discrete block (DiscreteIntegrator, DiscreteTransferFunction...), or move it out of the subsystem");
  }

  // A Subsystem's `enable` (true: an enabled subsystem, docs/diagram-format.md#48-simulinks-common-blocks) and `on_enable` ("held", the
  // default, or "reset"), read as written: none for a subsystem that is not enabled, else whether
  // its states reset. Refuses `on_enable` on a subsystem that is not enabled.
  static std::optional<bool> enabled_subsystem(const Diagram& diagram, const DiagramBlock& b, const std::string& path) {
    const Json& params = b.params;
    if (!params.is_object()) return std::nullopt;
    auto where = [&](const char* name) {
      Where w = diagram.where_of(b.node, {"params", name});
      w.block = path;
      w.type = b.type;
      w.parameter = name;
      return w;
    };
    bool enabled = false;
    if (params.contains("enable")) {
      const Json& v = params["enable"];
      if (!v.is_boolean())
        throw Error("expected true or false; found " + v.dump(), where("enable"),
                    "\"enable\": true gives the subsystem an input port 'enable'");
      enabled = v.get<bool>();
    }
    if (!params.contains("on_enable")) return enabled ? std::optional<bool>(false) : std::nullopt;
    const Json& v = params["on_enable"];
    if (!enabled)
      throw Error("'on_enable' says what an enabled subsystem's states do when it is enabled again, and this "
                  "subsystem has no \"enable\": true",
                  where("on_enable"), "add \"enable\": true to its params, or remove 'on_enable'");
    const std::vector<std::string> choices = {"held", "reset"};
    if (!v.is_string()) throw Error("expected one of: held, reset; found " + v.dump(), where("on_enable"));
    const std::string text = v.get<std::string>();
    if (text != "held" && text != "reset")
      throw Error("'" + text + "' is not a choice (held, reset)", where("on_enable"), did_you_mean(text, choices));
    return text == "reset";
  }

  // A block the engine adds (engine/compile/enabled.hpp, state_port.hpp), at the end of the flat list.
  int engine_block(std::unique_ptr<Block> block, const std::string& path, const std::string& type,
                   std::optional<SampleTime> sample) {
    FlatBlock flat;
    flat.block = std::move(block);
    flat.path = path;
    flat.type = type;
    flat.sample = sample.value_or(SampleTime{});
    flat.sample_given = sample.has_value();
    BlockAccess::set_period(*flat.block, dt_ * static_cast<double>(flat.sample.period));
    flat.sources.assign(flat.block->input_count(), {-1, -1});
    flat.output_sizes.assign(flat.block->output_count(), Size{});
    if (resolved_) resolved_->push_back({static_cast<int>(flat_.blocks.size()), nullptr, Params(), flat.sample});
    flat_.blocks.push_back(std::move(flat));
    return static_cast<int>(flat_.blocks.size()) - 1;
  }

  void port_block(const Diagram& diagram, const DiagramBlock& b, int index, const std::string& path,
                  const BlockInfo& info, Local& local) {
    check_param_names(info, b, diagram, path);
    Instance& inst = instances_[index];
    if (inst.parent < 0)
      throw Error(b.type + " belongs inside a subsystem's diagram", block_where(diagram, b, path),
                  "the top-level diagram has no ports; use a source or a sink");
    const bool is_in = info.role == StructureRole::Inport;
    local.kind = is_in ? Kind::Inport : Kind::Outport;
    const std::string& name = b.port_name();
    if (!inst.port_names[is_in ? 0 : 1].insert(name).second)
      throw Error("two " + b.type + " blocks name the port '" + name + "'", block_where(diagram, b, path));
    std::vector<int>& ports = is_in ? inst.inports : inst.outports;
    local.port_number = static_cast<int>(ports.size());
    ports.push_back(static_cast<int>(inst.blocks.size()));
    if (is_in) add_output(local, "out");
    else add_input(local, "in");
  }

  // A block's params resolved, from wherever it keeps them as written (DiagramBlock::params).
  static Params block_params(const Diagram& diagram, const DiagramBlock& b, const std::string& path,
                             const BlockInfo& info, const ResolveContext& context) {
    if (b.params_node != JsonDocument::kNoNode && diagram.document)
      return resolve_params(info, *diagram.document, b.params_node, path, diagram.where_of(b.node), context);
    return resolve_params(info, b.params, path, diagram.where_of(b.node), context);
  }

  void real_block(const Diagram& diagram, const DiagramBlock& b, int index, const std::string& path,
                  std::optional<SampleTime> sample, const BlockInfo& info, Local& local) {
    ResolveContext& context = instances_[index].context;
    context.block_node = b.node;
    FlatBlock flat;
    if (resolved_) {
      try {
        resolved_->push_back({static_cast<int>(flat_.blocks.size()), &info, block_params(diagram, b, path, info, context),
                              sample.value_or(SampleTime{})});
      } catch (const Error& e) {
        throw e.with_where(block_where(diagram, b, path));
      }
      local.kind = Kind::Real;
      local.flat = static_cast<int>(flat_.blocks.size());
      flat_.blocks.emplace_back();  // its place, so that the flat indices are compile's
      return;
    }
    try {
      Params params = block_params(diagram, b, path, info, context);
      flat.block = info.make(params);
    } catch (const Error& e) {
      throw e.with_where(block_where(diagram, b, path));
    }
    flat.path = path;
    flat.type = b.type;
    flat.sample = sample.value_or(SampleTime{});
    flat.sample_given = sample.has_value();
    BlockAccess::set_period(*flat.block, dt_ * static_cast<double>(flat.sample.period));
    for (int i = 0; i < flat.block->input_count(); ++i) add_input(local, flat.block->input_port(i).name);
    for (int i = 0; i < flat.block->output_count(); ++i) add_output(local, flat.block->output_port(i).name);
    flat.sources.assign(flat.block->input_count(), {-1, -1});
    flat.output_sizes.assign(flat.block->output_count(), Size{});
    refuse_in_triggered(diagram, b, path, flat.block.get());
    local.kind = Kind::Real;
    add_state_ports(flat, sample, local);
    local.flat = static_cast<int>(flat_.blocks.size());
    flat_.blocks.push_back(std::move(flat));
  }

  // The StatePorts of a block's state outputs (engine/compile/state_port.hpp), listed just before
  // it (its own index is the flat list's size once they are added), with its sample time.
  void add_state_ports(const FlatBlock& owner, std::optional<SampleTime> sample, Local& local) {
    Block& block = *owner.block;
    int count = 0;
    for (int o = 0; o < block.output_count(); ++o) count += block.output_port(o).from_state ? 1 : 0;
    if (count == 0) return;
    const int owner_index = static_cast<int>(flat_.blocks.size()) + count;
    local.state_ports.assign(block.output_count(), -1);
    for (int o = 0; o < block.output_count(); ++o) {
      if (!block.output_port(o).from_state) continue;
      const std::string& port = block.output_port(o).name;
      // "v (state port)": how --check's execution order lists it.
      const std::string path = owner.path + " (" + port + " port)";
      const int proxy = engine_block(std::make_unique<StatePort>(Params(path, owner.type, owner.where()), block, o),
                                     path, owner.type, sample);
      flat_.blocks[proxy].sources[0] = {owner_index, o};
      local.state_ports[o] = proxy;
    }
  }

  static void check_param_names(const BlockInfo& info, const DiagramBlock& b, const Diagram& diagram,
                                const std::string& path) {
    if (b.params.is_null()) return;
    Where w = block_where(diagram, b, path);
    if (!b.params.is_object()) throw Error("'params' must be an object of name: value", w);
    for (const auto& [name, value] : b.params.items()) {
      Where pw = diagram.where_of(b.node, {"params", name});
      pw.block = path;
      pw.type = b.type;
      pw.parameter = name;
      if (!info.find_param(name))
        throw Error("unknown parameter '" + name + "' for " + info.type, pw, did_you_mean(name, info.param_names()));
      if (name == "port" && !value.is_string()) throw Error("expected the port's name, a string", pw);
    }
  }

  // resolve(): whether a block's parameters or sample time may take another value, naming a
  // parameter of its instance that changed.
  static bool may_change(const DiagramBlock& b, const Instance& inst) {
    if (inst.all_changed) return true;
    for (const std::string& name : b.names_used)
      if (inst.changed.count(name)) return true;
    return false;
  }

  // Whether a value as written names one of `names` ($NAME, or inside an expression, an array or
  // an object).
  static bool mentions(const Json& value, const std::set<std::string>& names) {
    if (names.empty()) return false;
    if (value.is_string()) {
      const std::string& text = value.get_ref<const std::string&>();
      if (text.find('$') == std::string::npos) return false;  // most strings: a file, a choice, a label
      std::string name;
      if (is_reference(value, &name)) return names.count(name) > 0;
      for (const std::string& n : dollar_names(text))
        if (names.count(n)) return true;
      return false;
    }
    if (value.is_array() || value.is_object())
      for (const auto& element : value)
        if (mentions(element, names)) return true;
    return false;
  }

  // `names` with every parameter of `diagram` whose value names one of them, and so on.
  static void close_over_parameters(const Diagram& diagram, std::set<std::string>& names) {
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto& [name, value] : diagram.parameters.items())
        if (!names.count(name) && mentions(value, names)) grew = names.insert(name).second;
    }
  }

  void apply_overrides(Instance& inst) {
    for (const auto& [name, value] : options_.overrides) {
      Where w;
      w.field = "--set " + name;
      if (!inst.scope->contains(name))
        throw Error("--set names an unknown parameter '" + name + "'", w,
                    inst.scope->names().empty() ? "the diagram declares no parameters"
                                                : did_you_mean(name, inst.scope->names()));
      inst.scope->override_value(name, inst.scope->evaluate(value, w), w);
    }
  }

  // The values a Subsystem block passes to its diagram's parameters (evaluated in its parent).
  void pass_down(Instance& inst, const Json& passed) {
    const PassOrigin& origin = pass_origin_;
    for (const auto& [name, value] : passed.items()) {
      Where w = origin.diagram->where_of(origin.block->node, {"params", "parameters", name});
      w.block = origin.path;
      w.type = "Subsystem";
      w.parameter = "parameters." + name;
      if (!inst.scope->contains(name))
        throw Error("the subsystem's diagram declares no parameter '" + name + "'", w,
                    inst.scope->names().empty() ? "declare it in the subsystem's \"parameters\""
                                                : did_you_mean(name, inst.scope->names()));
      inst.scope->override_value(name, value, w);
    }
  }

  // The entry `name` of the section a Definition parameter names, in the block's diagram or the
  // nearest enclosing one that has it.
  std::shared_ptr<const Definition> find_definition(int index, const ParamSpec& spec, const std::string& name) const {
    std::vector<std::string> visible;
    for (int i = index; i >= 0; i = instances_[i].parent) {
      for (const auto& d : instances_[i].diagram->definitions) {
        if (d->section != spec.section) continue;
        if (d->name == name) return d;
        visible.push_back(d->name);
      }
    }
    const std::string& key = spec.section;
    throw Error("unknown " + spec.entry + " '" + name + "'", {},
                visible.empty() ? "the diagram defines no " + key + ": add \"" + key + "\": {\"" + name + "\": \"" + key + "/" +
                                      name + ".json\"}"
                                : did_you_mean(name, visible));
  }

  // ---- links -----------------------------------------------------------------------------

  // The position of the port a link end names among the block's inputs or outputs: by name, by
  // 1-based number, or the only one when the end names none.
  int resolve_port(const Instance& inst, int block, const PortRef& ref, bool input) {
    const Local& local = inst.blocks[block];
    const std::span<const std::string_view> names = input ? inputs(local) : outputs(local);
    const std::string_view port = ref.port();
    if (!port.empty())
      if (const int found = find_port(names, port); found >= 0) return found;
    if (port.empty() && names.size() == 1) return 0;
    // Refused: where, and what was meant.
    const std::string side = input ? "input" : "output";
    Where w = inst.diagram->where_of(ref.node);
    w.block = local.path;
    w.type = local.written->type;
    if (port.empty()) {
      if (names.empty()) throw Error("block has no " + side + "s, so \"" + ref.text + "\" cannot be a link's " + (input ? "'to'" : "'from'"), w);
      std::vector<std::string> full;
      for (const auto& n : names) full.push_back(std::string(ref.block()) + "." + std::string(n));
      throw Error("block has " + std::to_string(names.size()) + " " + side + "s; name one in \"" + ref.text + "\"", w,
                  "write one of: " + join(full));
    }
    w.port = std::string(port);
    refuse_port_beyond_count(local, port, input, w);
    if (std::all_of(port.begin(), port.end(), ::isdigit)) {
      const long n = port.size() > 9 ? -1 : std::stol(w.port);
      if (n >= 1 && n <= static_cast<long>(names.size())) return static_cast<int>(n - 1);
      throw Error("no " + side + " number " + w.port + " (the block has " + std::to_string(names.size()) + ")", w);
    }
    if (local.kind == Kind::Real)
      if (std::string hint = flat_.blocks[local.flat].block->absent_port_hint(input, w.port); !hint.empty())
        throw Error("the block has no " + side + " '" + w.port + "' with its params as written", w, std::move(hint));
    throw Error("unknown " + side + " port '" + w.port + "'", w,
                names.empty() ? "the block has no " + side + "s"
                              : did_you_mean(port, std::vector<std::string>(names.begin(), names.end())));
  }

  // A link to port n (by number, or named like the ports, "in3") of a block with fewer ports
  // than n, whose count a parameter sets: refused naming that parameter and how to add a port.
  void refuse_port_beyond_count(const Local& local, std::string_view port, bool input, const Where& where) const {
    if (local.kind != Kind::Real) return;
    const Block& block = *flat_.blocks[local.flat].block;
    const PortCount* count = input ? block.input_count_source() : block.output_count_source();
    const int have = input ? block.input_count() : block.output_count();
    if (!count || have == 0) return;
    // The ports are named <stem>1..<stem>N: "in3" asks for the third.
    const std::string& first = input ? block.input_port(0).name : block.output_port(0).name;
    const std::string_view stem = std::string_view(first).substr(0, first.find_last_not_of("0123456789") + 1);
    std::string_view digits = port;
    if (!stem.empty() && port.substr(0, stem.size()) == stem) digits = port.substr(stem.size());
    if (digits.empty() || digits.size() > 6 || digits[0] == '0' || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      return;
    const int wanted = std::stoi(std::string(digits));
    if (wanted <= have) return;
    const std::string side = input ? "input" : "output";
    const std::string what = ordinal(wanted) + " " + side;
    const std::string parameter = count->parameter;
    std::string hint = *count->one_more == '\0'
                           ? "set `" + parameter + "` to " + std::to_string(wanted) + " for a " + what
                           : count->one_more + (wanted == have + 1 ? " for a " + what : " for each " + side + " up to the " + what);
    throw Error(block.type() + " '" + local.path + "' has " + std::to_string(have) + " " + side + (have == 1 ? "" : "s") +
                    " (" + parameter + ": " + value_text(block.params().to_json()[parameter]["value"]) + ")",
                where, std::move(hint));
  }

  // A parameter's value as the user wrote it, about: "\"++\"", "2", "[3, 1]".
  static std::string value_text(const Json& value) {
    if (value.is_number()) return number_text(value.get<double>());
    if (!value.is_array()) return value.dump();
    std::vector<std::string> items;
    for (const Json& v : value) items.push_back(value_text(v));
    return "[" + join(items) + "]";
  }

  // "third", "21st".
  static std::string ordinal(int n) {
    static const char* const words[] = {"zeroth", "first", "second", "third", "fourth", "fifth", "sixth",
                                        "seventh", "eighth", "ninth", "tenth", "eleventh", "twelfth"};
    if (n >= 0 && n <= 12) return words[n];
    const int tens = n % 100, units = n % 10;
    const char* suffix = (tens >= 11 && tens <= 13) ? "th" : units == 1 ? "st" : units == 2 ? "nd" : units == 3 ? "rd" : "th";
    return std::to_string(n) + suffix;
  }

  // A block with many ports (a Mux of hundreds of inputs) gets an index, so that linking each
  // of them stays constant time; a few are searched in place.
  int find_port(std::span<const std::string_view> names, std::string_view port) {
    if (names.size() <= 16) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == port) return static_cast<int>(i);
      return -1;
    }
    auto& index = port_index_[names.data()];
    if (index.empty())
      for (std::size_t i = 0; i < names.size(); ++i) index.emplace(names[i], static_cast<int>(i));
    const auto it = index.find(port);
    return it == index.end() ? -1 : it->second;
  }

  void add_link(int index, const DiagramLink& link) {
    Instance& inst = instances_[index];
    const int from_block = static_cast<int>(link.from.block_index);  // the loader found it
    const int from_port = resolve_port(inst, from_block, link.from, false);
    for (const PortRef& to : link.to) {
      const int to_block = static_cast<int>(to.block_index);
      const int to_port = resolve_port(inst, to_block, to, true);
      Local& local = inst.blocks[to_block];
      Feed& feed = feeds(local)[to_port];
      if (feed.block >= 0) {
        Where w = inst.diagram->where_of(to.node);
        w.block = local.path;
        w.type = local.written->type;
        w.port = std::string(inputs(local)[to_port]);
        throw Error("input has two sources: '" + std::string(feed.from->block()) + "' (line " +
                        std::to_string(inst.diagram->where_of(feed.to->node).line) + ") and '" + link.from.text + "'",
                    w, "an input has exactly one source; an output may feed many inputs");
      }
      feed = Feed{from_block, from_port, &link.from, &to};
    }
  }

  // The real block output that drives (instance, block, output port), through subsystem ports.
  std::pair<int, int> driver(int index, int block, int port, int depth = 0) const {
    if (depth > 1000) throw Error("subsystem ports form a cycle");
    const Instance& inst = instances_[index];
    const Local& local = inst.blocks[block];
    switch (local.kind) {
      case Kind::Real:
        if (!local.state_ports.empty() && local.state_ports[port] >= 0) return {local.state_ports[port], 0};
        return {local.flat, port};
      case Kind::Subsystem: {
        if (!local.held.empty()) return {local.held[port], 0};
        const Instance& child = instances_[local.child];
        const Local& outport = child.blocks[child.outports[port]];
        const Feed& feed = feeds(outport)[0];
        if (feed.block < 0) throw Error("the Outport is not connected inside the subsystem", outport.where());
        return driver(local.child, feed.block, feed.port, depth + 1);
      }
      case Kind::Inport: {
        const Instance& parent = instances_[inst.parent];
        const Local& subsystem = parent.blocks[inst.index_in_parent];
        const Feed& feed = feeds(subsystem)[local.port_number];
        if (feed.block < 0) {
          Where w = subsystem.where();
          w.port = std::string(inputs(subsystem)[local.port_number]);
          throw Error("input is not connected", w, "connect it with a link {\"from\": ..., \"to\": \"" +
                                                       subsystem.written->name + "." + w.port + "\"}");
        }
        return driver(inst.parent, feed.block, feed.port, depth + 1);
      }
      case Kind::Outport:
        break;
    }
    throw Error("an Outport has no output inside its diagram", local.where());
  }

  void connect(int index) {
    const Instance& inst = instances_[index];
    for (int b = 0; b < static_cast<int>(inst.blocks.size()); ++b) {
      const Local& local = inst.blocks[b];
      for (std::size_t i = 0; i < local.input_count; ++i) {
        const Feed& feed = feeds(local)[i];
        if (feed.block < 0) {
          Where w = local.where();
          w.port = std::string(inputs(local)[i]);
          throw Error("input is not connected", w,
                      "connect it with a link {\"from\": ..., \"to\": \"" + local.written->name + "." + std::string(inputs(local)[i]) + "\"}");
        }
        if (local.kind == Kind::Real) flat_.blocks[local.flat].sources[i] = driver(index, feed.block, feed.port);
      }
      if (local.gate < 0) continue;
      for (int j = 0; j < local.gate_inputs; ++j) {
        const Feed& gate_input = feeds(local)[local.input_count - local.gate_inputs + j];
        flat_.blocks[local.gate].sources[j] = driver(index, gate_input.block, gate_input.port);
      }
      const Instance& child = instances_[local.child];
      for (std::size_t o = 0; o < local.held.size(); ++o) {
        const Local& outport = child.blocks[child.outports[o]];
        const Feed& feed = feeds(outport)[0];
        if (feed.block < 0) throw Error("the Outport is not connected inside the subsystem", outport.where());
        flat_.blocks[local.held[o]].sources[0] = driver(local.child, feed.block, feed.port);
      }
    }
  }

  const Registry& registry_;
  const CompileOptions& options_;
  const double dt_;
  FlatDiagram flat_;
  int group_ = -1;  // the enabled or triggered subsystem being instantiated (FlatDiagram::groups), or -1
  std::vector<ResolvedBlock>* resolved_ = nullptr;  // resolve(): the blocks' parameters go here
  const std::set<std::string>* changed_ = nullptr;  // resolve(): the top-level names changed, or all
  struct PassChanged {
    bool all = true;
    std::set<std::string> names;
  };
  PassChanged pass_changed_;  // resolve(): what the Subsystem being instantiated passes changed
  std::deque<Instance> instances_;
  // The Subsystem block whose diagram is being instantiated, for messages about what it passes.
  struct PassOrigin {
    const Diagram* diagram = nullptr;
    std::string path;
    const DiagramBlock* block = nullptr;
  };
  PassOrigin pass_origin_;
  std::map<const std::string_view*, std::unordered_map<std::string_view, int>> port_index_;
  // Every Local's port names and feeds (Local::first_input ... and first_output ...).
  std::vector<std::string_view> input_names_, output_names_;
  std::vector<Feed> feeds_;
};

}  // namespace

FlatDiagram flatten(const Diagram& diagram, const Registry& registry, const CompileOptions& options, double dt) {
  return Flattener(registry, options, dt).run(diagram);
}

std::vector<ResolvedBlock> resolve_blocks(const Diagram& diagram, const Registry& registry, const CompileOptions& options,
                                          double dt, const std::set<std::string>* changed) {
  return Flattener(registry, options, dt).resolve(diagram, changed);
}

}  // namespace blockrun
