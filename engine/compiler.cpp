#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <queue>
#include <set>

#include "engine/program.hpp"
#include "engine/resolve.hpp"
#include "engine/scope.hpp"

namespace blockrun {

std::vector<std::string> Program::execution_order() const {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const ProgramBlock& b = blocks_[i];
    std::string line = std::to_string(i + 1) + ". " + b.path + " (" + b.type + ")";
    if (b.period_steps != 1 || b.offset_steps != 0)
      line += " every " + std::to_string(b.period_steps) + " steps from step " + std::to_string(b.offset_steps);
    std::string inputs;
    for (int in = 0; in < b.block->input_count(); ++in) {
      const auto [src, port] = b.sources[in];
      inputs += (inputs.empty() ? "" : ", ") + b.block->input_port(in).name + " <- " + blocks_[src].path + "." +
                blocks_[src].block->output_port(port).name;
      if (!b.block->input_port(in).feedthrough) inputs += " (not feedthrough)";
    }
    if (!inputs.empty()) line += ": " + inputs;
    lines.push_back(line);
  }
  return lines;
}

const ProgramBlock* Program::find(const std::string& path) const {
  for (const auto& b : blocks_)
    if (b.path == path) return &b;
  return nullptr;
}

namespace {

struct SampleTime {
  long period = 1;
  long offset = 0;
};

}  // namespace

class Compiler {
 public:
  Compiler(const Registry& registry, const CompileOptions& options) : registry_(registry), options_(options) {}

  Program compile(const DiagramModel& model) {
    const SimulationModel& sim = *model.simulation;
    program_.name_ = model.name;
    program_.file_ = model.file;
    program_.dt_ = sim.dt;
    program_.t_start_ = sim.t_start;
    program_.t_final_ = options_.t_final.value_or(sim.t_final);
    program_.seed_ = options_.seed.value_or(sim.seed);
    if (program_.t_final_ < program_.t_start_)
      throw Error("t_final (" + number_text(program_.t_final_) + ") is before t_start (" +
                      number_text(program_.t_start_) + ")",
                  model.where("/simulation"));
    program_.steps_ = std::lround((program_.t_final_ - program_.t_start_) / program_.dt_);

    instantiate(model, "", -1, "", std::nullopt, nullptr);
    for (std::size_t i = 0; i < instances_.size(); ++i) connect(static_cast<int>(i));
    const std::vector<int> order = sort();  // loops first: they also leave sizes undecidable
    infer_sizes();
    allocate(order);
    return std::move(program_);
  }

 private:
  enum class Kind { Real, Subsystem, Inport, Outport };
  struct Local {
    Kind kind = Kind::Real;
    int flat = -1;
    int child = -1;
    std::vector<std::string> inputs, outputs;
    const BlockModel* model = nullptr;
    std::string path;
    Where where;
  };
  struct Feed {
    std::string block;
    int port = 0;
    Where where;
  };
  struct Instance {
    const DiagramModel* model = nullptr;
    std::string prefix;
    int parent = -1;
    std::string name_in_parent;
    std::unique_ptr<ParameterScope> scope;
    std::map<std::string, Local> blocks;
    std::vector<std::string> inports, outports;  // Inport / Outport block names, in port order
    std::map<std::pair<std::string, int>, Feed> feeds;  // (block, input) -> its source
  };
  struct Flat {
    std::unique_ptr<Block> block;
    std::string path, type;
    Where where;
    SampleTime sample;
    std::vector<std::pair<int, int>> sources;
    std::vector<Size> output_sizes;
    std::vector<bool> output_known;
  };

  // ---- flattening ------------------------------------------------------------------------

  std::string path_of(const std::string& prefix, const std::string& name) const {
    return prefix.empty() ? name : prefix + "/" + name;
  }

  Where block_where(const DiagramModel& model, const BlockModel& b, const std::string& path) const {
    Where w = model.where(b.pointer);
    w.block = path;
    w.type = b.type;
    return w;
  }

  void instantiate(const DiagramModel& model, const std::string& prefix, int parent, const std::string& name_in_parent,
                   std::optional<SampleTime> inherited, const Json* passed) {
    const int index = static_cast<int>(instances_.size());
    instances_.emplace_back();
    {
      Instance& inst = instances_.back();
      inst.model = &model;
      inst.prefix = prefix;
      inst.parent = parent;
      inst.name_in_parent = name_in_parent;
      inst.scope = std::make_unique<ParameterScope>();
      for (const auto& [name, value] : model.parameters.items()) {
        Where w = model.where("/parameters/" + name);
        w.field = "parameter '" + name + "'";
        inst.scope->declare(name, value, w);
      }
      if (parent < 0) apply_overrides(inst);
      if (passed) pass_down(inst, *passed);
      if (registry_.robot_check())
        for (const auto& robot : model.robots) registry_.robot_check()(robot.ref);
    }

    for (const BlockModel& b : model.blocks) {
      const std::string path = path_of(prefix, b.name);
      const Where where = block_where(model, b, path);
      const BlockInfo& info = registry_.get(b.type);
      Local local;
      local.model = &b;
      local.path = path;
      local.where = where;
      std::optional<SampleTime> sample = inherited;
      if (b.sample_time) sample = sample_time(*b.sample_time, *instances_[index].scope, model, b, path);

      switch (info.role) {
        case StructureRole::Subsystem: {
          check_param_names(info, b, model, path);
          const Json passed_values = b.params.value("parameters", Json::object());
          if (!passed_values.is_object()) {
            Where w = model.where(b.pointer + "/params/parameters");
            w.block = path;
            w.parameter = "parameters";
            throw Error("'parameters' must be an object of name: value", w);
          }
          Json evaluated = Json::object();
          for (const auto& [name, value] : passed_values.items()) {
            Where w = model.where(b.pointer + "/params/parameters/" + name);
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
          Json passed_with_where = Json::object();
          passed_with_where["values"] = evaluated;
          passed_with_where["block"] = path;
          passed_with_where["pointer"] = b.pointer + "/params/parameters";
          pass_origin_ = {&model, path};
          instantiate(*b.subsystem, path, index, b.name, sample, &passed_with_where);
          const Instance& child = instances_[local.child];
          for (const auto& in : child.inports) local.inputs.push_back(port_name(child, in));
          for (const auto& out : child.outports) local.outputs.push_back(port_name(child, out));
          break;
        }
        case StructureRole::Inport:
        case StructureRole::Outport: {
          check_param_names(info, b, model, path);
          Instance& inst = instances_[index];
          if (parent < 0)
            throw Error(b.type + " belongs inside a subsystem's diagram", where,
                        "the top-level diagram has no ports; use a source or a sink");
          const bool is_in = info.role == StructureRole::Inport;
          local.kind = is_in ? Kind::Inport : Kind::Outport;
          const std::string name = port_name_of(b);
          for (const auto& other : is_in ? inst.inports : inst.outports)
            if (port_name_of(*inst.blocks.at(other).model) == name)
              throw Error("two " + b.type + " blocks name the port '" + name + "'", where);
          (is_in ? inst.inports : inst.outports).push_back(b.name);
          if (is_in) local.outputs = {"out"};
          else local.inputs = {"in"};
          break;
        }
        case StructureRole::None: {
          ResolveContext context;
          context.scope = instances_[index].scope.get();
          context.base_dir = model.base_dir;
          context.robot = [this, index](const std::string& name) { return find_robot(index, name); };
          context.locate = [&model, &b](const std::string& param) {
            return model.where(b.pointer + "/params/" + param);
          };
          Flat flat;
          try {
            Params params = resolve_params(info, b.params, path, where, context);
            flat.block = info.make(params);
          } catch (const Error& e) {
            throw e.with_where(where);
          }
          flat.path = path;
          flat.type = b.type;
          flat.where = where;
          flat.sample = sample.value_or(SampleTime{});
          BlockAccess::set_period(*flat.block, program_.dt_ * static_cast<double>(flat.sample.period));
          for (int i = 0; i < flat.block->input_count(); ++i) local.inputs.push_back(flat.block->input_port(i).name);
          for (int i = 0; i < flat.block->output_count(); ++i) local.outputs.push_back(flat.block->output_port(i).name);
          flat.sources.assign(flat.block->input_count(), {-1, -1});
          flat.output_sizes.assign(flat.block->output_count(), Size{});
          flat.output_known.assign(flat.block->output_count(), false);
          local.kind = Kind::Real;
          local.flat = static_cast<int>(flats_.size());
          flats_.push_back(std::move(flat));
          break;
        }
      }
      instances_[index].blocks.emplace(b.name, std::move(local));
    }

    for (const LinkModel& link : model.links) add_link(index, link);
  }

  static std::string port_name_of(const BlockModel& b) {
    if (b.params.is_object() && b.params.contains("port") && b.params["port"].is_string())
      return b.params["port"].get<std::string>();
    return b.name;
  }
  std::string port_name(const Instance& inst, const std::string& block) const {
    return port_name_of(*inst.blocks.at(block).model);
  }

  void check_param_names(const BlockInfo& info, const BlockModel& b, const DiagramModel& model,
                         const std::string& path) const {
    if (b.params.is_null()) return;
    Where w = block_where(model, b, path);
    if (!b.params.is_object()) throw Error("'params' must be an object of name: value", w);
    for (const auto& [name, value] : b.params.items()) {
      Where pw = model.where(b.pointer + "/params/" + name);
      pw.block = path;
      pw.type = b.type;
      pw.parameter = name;
      if (!info.find_param(name))
        throw Error("unknown parameter '" + name + "' for " + info.type, pw, did_you_mean(name, info.param_names()));
      if (name == "port" && !value.is_string()) throw Error("expected the port's name, a string", pw);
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

  void pass_down(Instance& inst, const Json& passed) {
    const auto& [parent_model, block_path] = pass_origin_;
    for (const auto& [name, value] : passed["values"].items()) {
      Where w = parent_model->where(passed["pointer"].get<std::string>() + "/" + name);
      w.block = block_path;
      w.type = "Subsystem";
      w.parameter = "parameters." + name;
      if (!inst.scope->contains(name))
        throw Error("the subsystem's diagram declares no parameter '" + name + "'", w,
                    inst.scope->names().empty() ? "declare it in the subsystem's \"parameters\""
                                                : did_you_mean(name, inst.scope->names()));
      inst.scope->override_value(name, value, w);
    }
  }

  RobotRef find_robot(int index, const std::string& name) const {
    std::vector<std::string> visible;
    for (int i = index; i >= 0; i = instances_[i].parent) {
      for (const auto& r : instances_[i].model->robots) {
        if (r.name == name) return r.ref;
        visible.push_back(r.name);
      }
    }
    throw Error("unknown robot '" + name + "'", {},
                visible.empty() ? "the diagram defines no robots: add \"robots\": {\"" + name + "\": \"robots/" + name + ".json\"}"
                                : did_you_mean(name, visible));
  }

  SampleTime sample_time(const Json& written, const ParameterScope& scope, const DiagramModel& model,
                         const BlockModel& b, const std::string& path) const {
    Where w = model.where(b.pointer + "/sample_time");
    w.block = path;
    w.type = b.type;
    w.field = "sample_time";
    Eigen::MatrixXd v;
    try {
      v = json_to_matrix(scope.evaluate(written, w), scope, false);
    } catch (const Error& e) {
      throw e.with_where(w);
    }
    if (v.cols() != 1 || v.rows() > 2)
      throw Error("sample_time must be a period or [period, offset], found " + written.dump(), w);
    const double dt = program_.dt_;
    const double period = v(0);
    const double offset = v.rows() == 2 ? v(1) : 0.0;
    auto steps_of = [&](double seconds, const char* what) {
      const double ratio = seconds / dt;
      const long steps = std::lround(ratio);
      if (std::abs(ratio - static_cast<double>(steps)) > 1e-9 * std::max(1.0, std::abs(ratio)))
        throw Error(std::string("sample_time ") + what + " " + number_text(seconds) + " is not a whole multiple of dt = " +
                        number_text(dt),
                    w, "try " + number_text(static_cast<double>(std::max(1L, steps)) * dt));
      return steps;
    };
    SampleTime s;
    s.period = steps_of(period, "period");
    s.offset = steps_of(offset, "offset");
    if (s.period < 1) throw Error("sample_time period must be > 0, found " + written.dump(), w);
    if (s.offset < 0 || s.offset >= s.period)
      throw Error("sample_time offset must satisfy 0 <= offset < period, found " + written.dump(), w);
    return s;
  }

  // ---- links -----------------------------------------------------------------------------

  int resolve_port(const Instance& inst, const PortRef& ref, bool input) const {
    const Local& local = inst.blocks.at(ref.block);
    const std::vector<std::string>& names = input ? local.inputs : local.outputs;
    const std::string side = input ? "input" : "output";
    Where w = inst.model->where(ref.pointer);
    w.block = local.path;
    w.type = local.model->type;
    if (ref.port.empty()) {
      if (names.size() == 1) return 0;
      if (names.empty()) throw Error("block has no " + side + "s, so \"" + ref.text + "\" cannot be a link's " + (input ? "'to'" : "'from'"), w);
      throw Error("block has " + std::to_string(names.size()) + " " + side + "s; name one in \"" + ref.text + "\"", w,
                  "write one of: " + join([&] {
                    std::vector<std::string> full;
                    for (const auto& n : names) full.push_back(ref.block + "." + n);
                    return full;
                  }()));
    }
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == ref.port) return static_cast<int>(i);
    if (std::all_of(ref.port.begin(), ref.port.end(), ::isdigit)) {
      const long n = std::stol(ref.port);
      if (n >= 1 && n <= static_cast<long>(names.size())) return static_cast<int>(n - 1);
      w.port = ref.port;
      throw Error("no " + side + " number " + ref.port + " (the block has " + std::to_string(names.size()) + ")", w);
    }
    w.port = ref.port;
    throw Error("unknown " + side + " port '" + ref.port + "'", w,
                names.empty() ? "the block has no " + side + "s" : did_you_mean(ref.port, names));
  }

  void add_link(int index, const LinkModel& link) {
    Instance& inst = instances_[index];
    const int from_port = resolve_port(inst, link.from, false);
    for (const PortRef& to : link.to) {
      const int to_port = resolve_port(inst, to, true);
      const auto key = std::make_pair(to.block, to_port);
      Where w = inst.model->where(to.pointer);
      if (auto it = inst.feeds.find(key); it != inst.feeds.end()) {
        const Local& local = inst.blocks.at(to.block);
        w.block = local.path;
        w.type = local.model->type;
        w.port = local.inputs[to_port];
        throw Error("input has two sources: '" + it->second.block + "' (line " + std::to_string(it->second.where.line) +
                        ") and '" + link.from.text + "'",
                    w, "an input has exactly one source; an output may feed many inputs");
      }
      inst.feeds[key] = Feed{link.from.block, from_port, w};
    }
  }

  // The real block output that drives (instance, block, output port), through subsystem ports.
  std::pair<int, int> driver(int index, const std::string& block, int port, int depth = 0) const {
    if (depth > 1000) throw Error("subsystem ports form a cycle");
    const Instance& inst = instances_[index];
    const Local& local = inst.blocks.at(block);
    switch (local.kind) {
      case Kind::Real:
        return {local.flat, port};
      case Kind::Subsystem: {
        const Instance& child = instances_[local.child];
        const std::string& outport = child.outports[port];
        auto it = child.feeds.find({outport, 0});
        if (it == child.feeds.end()) {
          Where w = child.blocks.at(outport).where;
          throw Error("the Outport is not connected inside the subsystem", w);
        }
        return driver(local.child, it->second.block, it->second.port, depth + 1);
      }
      case Kind::Inport: {
        const Instance& parent = instances_[inst.parent];
        const int number = static_cast<int>(std::find(inst.inports.begin(), inst.inports.end(), block) - inst.inports.begin());
        auto it = parent.feeds.find({inst.name_in_parent, number});
        if (it == parent.feeds.end()) {
          Where w = parent.blocks.at(inst.name_in_parent).where;
          w.port = port_name(inst, block);
          throw Error("input is not connected", w, "connect it with a link {\"from\": ..., \"to\": \"" +
                                                       inst.name_in_parent + "." + port_name(inst, block) + "\"}");
        }
        return driver(inst.parent, it->second.block, it->second.port, depth + 1);
      }
      case Kind::Outport:
        break;
    }
    throw Error("an Outport has no output inside its diagram", local.where);
  }

  void connect(int index) {
    const Instance& inst = instances_[index];
    for (const BlockModel& b : inst.model->blocks) {
      const Local& local = inst.blocks.at(b.name);
      for (std::size_t i = 0; i < local.inputs.size(); ++i) {
        auto it = inst.feeds.find({b.name, static_cast<int>(i)});
        if (it == inst.feeds.end()) {
          Where w = local.where;
          w.port = local.inputs[i];
          throw Error("input is not connected", w,
                      "connect it with a link {\"from\": ..., \"to\": \"" + b.name + "." + local.inputs[i] + "\"}");
        }
        if (local.kind == Kind::Real) flats_[local.flat].sources[i] = driver(index, it->second.block, it->second.port);
      }
    }
  }

  // ---- sizes -----------------------------------------------------------------------------

  class FlatSizes final : public SizeContext {
   public:
    FlatSizes(Compiler& c, int b) : c_(c), b_(b) {}
    Size input(int i) const override {
      const auto [src, port] = c_.flats_[b_].sources[i];
      if (!c_.flats_[src].output_known[port]) throw SizeNotReady{};
      return c_.flats_[src].output_sizes[port];
    }
    bool input_known(int i) const override {
      const auto [src, port] = c_.flats_[b_].sources[i];
      return c_.flats_[src].output_known[port];
    }
    void set_output(int i, Size s) override {
      Flat& f = c_.flats_[b_];
      if (s.rows < 1 || s.cols < 1) throw error("output '" + f.block->output_port(i).name + "' would be " + s.str());
      if (f.output_known[i] && !(f.output_sizes[i] == s) && c_.guessed_[b_]) throw GuessRevised{b_, i, s};
      if (f.output_known[i] && !(f.output_sizes[i] == s))
        throw error("output '" + f.block->output_port(i).name + "' is " + f.output_sizes[i].str() + " and " + s.str() +
                    " at once");
      if (!f.output_known[i]) c_.progress_ = true;
      f.output_sizes[i] = s;
      f.output_known[i] = true;
    }
    std::string source_of(int i) const override {
      const auto [src, port] = c_.flats_[b_].sources[i];
      return "'" + c_.flats_[src].path + "." + c_.flats_[src].block->output_port(port).name + "'";
    }
    Error input_error(int i, const std::string& message, const std::string& hint = {}) const override {
      Where w = c_.flats_[b_].where;
      w.port = c_.flats_[b_].block->input_port(i).name;
      std::string m = message;
      if (m.find("(from ") == std::string::npos) m = "from " + source_of(i) + ": " + m;
      return Error(m, w, hint);
    }
    Error error(const std::string& message, const std::string& hint = {}) const override {
      return Error(message, c_.flats_[b_].where, hint);
    }

   private:
    Compiler& c_;
    int b_;
  };

  // Sizes flow from sources and parameters to a fixpoint. A loop whose blocks all take their size
  // from their inputs (a UnitDelay with a scalar `initial` beside Sums and Gains) has no such
  // source: then a block with state and no feedthrough input, where the loop is cut, is assumed
  // to output a scalar (Simulink's default), and if its input turns out larger the assumption is
  // revised to that size and the sizes are worked out again.
  struct GuessRevised {
    int block, port;
    Size size;
  };

  void infer_sizes() {
    std::map<std::pair<int, int>, Size> guesses;  // (block, output) -> assumed size
    for (std::size_t attempt = 0;; ++attempt) {
      try {
        infer_sizes_once(guesses);
        return;
      } catch (const GuessRevised& r) {
        if (attempt > 2 * flats_.size())
          throw Error("signal sizes do not settle around a loop", flats_[r.block].where,
                      "give a UnitDelay or DiscreteIntegrator in the loop an 'initial' of the right size");
        guesses[{r.block, r.port}] = r.size;
      }
    }
  }

  void infer_sizes_once(const std::map<std::pair<int, int>, Size>& revised) {
    for (Flat& f : flats_) f.output_known.assign(f.output_known.size(), false);
    guessed_.assign(flats_.size(), false);
    std::vector<int> pending(flats_.size());
    for (std::size_t i = 0; i < flats_.size(); ++i) pending[i] = static_cast<int>(i);
    while (!pending.empty()) {
      do {
        progress_ = false;
        std::vector<int> still;
        for (int b : pending) {
          FlatSizes sizes(*this, b);
          try {
            flats_[b].block->infer_sizes(sizes);
            for (int o = 0; o < flats_[b].block->output_count(); ++o)
              if (!flats_[b].output_known[o])
                throw Error("block did not say the size of its output '" + flats_[b].block->output_port(o).name + "'",
                            flats_[b].where, "a bug in the block type");
            progress_ = true;
          } catch (const SizeNotReady&) {
            still.push_back(b);
          }
        }
        pending.swap(still);
      } while (!pending.empty() && progress_);
      if (pending.empty()) return;
      // Stuck: assume the outputs of the first block that cuts a loop (state, no feedthrough input).
      auto cut = std::find_if(pending.begin(), pending.end(), [&](int b) {
        const Block& block = *flats_[b].block;
        if (!block.has_state() || guessed_[b]) return false;
        for (int i = 0; i < block.input_count(); ++i)
          if (block.input_port(i).feedthrough) return false;
        return true;
      });
      if (cut == pending.end()) {
        std::vector<std::string> names;
        for (int b : pending) names.push_back(flats_[b].path);
        throw Error("cannot work out the signal sizes of: " + join(names) +
                        " (each waits for another's size, around a loop)",
                    flats_[pending.front()].where,
                    "give a UnitDelay or DiscreteIntegrator in the loop an 'initial' of the right size");
      }
      Flat& f = flats_[*cut];
      guessed_[*cut] = true;
      for (int o = 0; o < f.block->output_count(); ++o) {
        if (f.output_known[o]) continue;
        auto it = revised.find({*cut, o});
        f.output_sizes[o] = it != revised.end() ? it->second : Size{1, 1};
        f.output_known[o] = true;
      }
    }
  }

  // ---- sorting ---------------------------------------------------------------------------

  std::vector<int> sort() const {
    const int n = static_cast<int>(flats_.size());
    std::vector<int> waiting(n, 0);
    std::vector<std::vector<int>> consumers(n);
    for (int b = 0; b < n; ++b) {
      for (int i = 0; i < flats_[b].block->input_count(); ++i) {
        if (!flats_[b].block->input_port(i).feedthrough) continue;
        consumers[flats_[b].sources[i].first].push_back(b);
        ++waiting[b];
      }
    }
    std::priority_queue<int, std::vector<int>, std::greater<int>> ready;  // listing order first
    for (int b = 0; b < n; ++b)
      if (waiting[b] == 0) ready.push(b);
    std::vector<int> order;
    while (!ready.empty()) {
      const int b = ready.top();
      ready.pop();
      order.push_back(b);
      for (int c : consumers[b])
        if (--waiting[c] == 0) ready.push(c);
    }
    if (static_cast<int>(order.size()) == n) return order;

    // An algebraic loop: walk back along feedthrough inputs among the blocks left until one repeats.
    int b = 0;
    while (waiting[b] == 0) ++b;
    std::vector<int> walk;
    std::vector<int> seen_at(n, -1);
    while (seen_at[b] < 0) {
      seen_at[b] = static_cast<int>(walk.size());
      walk.push_back(b);
      for (int i = 0; i < flats_[b].block->input_count(); ++i) {
        const int src = flats_[b].sources[i].first;
        if (flats_[b].block->input_port(i).feedthrough && waiting[src] > 0) {
          b = src;
          break;
        }
      }
    }
    std::vector<int> loop(walk.begin() + seen_at[b], walk.end());
    std::reverse(loop.begin(), loop.end());
    std::vector<std::string> names;
    for (int x : loop) names.push_back(flats_[x].path);
    names.push_back(flats_[loop.front()].path);
    throw Error("algebraic loop: " + join(names, " -> ") + " (every block in it feeds the next directly)",
                flats_[loop.front()].where,
                "break it with a UnitDelay or a forward-Euler DiscreteIntegrator");
  }

  // ---- buffers ---------------------------------------------------------------------------

  void allocate(const std::vector<int>& order) {
    std::vector<int> position(flats_.size());
    for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
    std::vector<std::vector<std::size_t>> offsets(flats_.size());
    std::vector<std::vector<bool>> used(flats_.size());
    std::size_t total = 0;
    for (std::size_t b = 0; b < flats_.size(); ++b) {
      used[b].assign(flats_[b].output_sizes.size(), false);
      for (const Size& s : flats_[b].output_sizes) {
        offsets[b].push_back(total);
        total += static_cast<std::size_t>(s.count());
      }
    }
    for (const Flat& f : flats_)
      for (const auto& [src, port] : f.sources) used[src][port] = true;
    program_.arena_.assign(total, 0.0);
    double* arena = program_.arena_.data();

    for (int b : order) {
      Flat& f = flats_[b];
      for (int o = 0; o < f.block->output_count(); ++o)
        BlockAccess::bind_output(*f.block, o, arena + offsets[b][o], f.output_sizes[o], used[b][o]);
      for (int i = 0; i < f.block->input_count(); ++i) {
        const auto [src, port] = f.sources[i];
        BlockAccess::bind_input(*f.block, i, arena + offsets[src][port], flats_[src].output_sizes[port]);
      }
      ProgramBlock pb;
      pb.path = f.path;
      pb.type = f.type;
      pb.where = f.where;
      pb.period_steps = f.sample.period;
      pb.offset_steps = f.sample.offset;
      for (const auto& [src, port] : f.sources) pb.sources.emplace_back(position[src], port);
      pb.block = std::move(f.block);
      program_.blocks_.push_back(std::move(pb));
    }
  }

  const Registry& registry_;
  const CompileOptions& options_;
  Program program_;
  std::deque<Instance> instances_;
  std::vector<Flat> flats_;
  bool progress_ = false;
  std::vector<bool> guessed_;  // blocks whose output sizes were assumed to cut a loop
  std::pair<const DiagramModel*, std::string> pass_origin_;
};

Program compile(const DiagramModel& model, const Registry& registry, const CompileOptions& options) {
  if (!model.simulation) throw Error("the diagram has no 'simulation'", model.where());
  Compiler compiler(registry, options);
  return compiler.compile(model);
}

}  // namespace blockrun
