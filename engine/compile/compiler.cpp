// compile(): the passes of engine/compile/flat_diagram.hpp, in order. Each is in a file of its name.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include "engine/compile/arena.hpp"
#include "engine/compile/flatten.hpp"
#include "engine/compile/input_points.hpp"
#include "engine/compile/loops.hpp"
#include "engine/compile/program.hpp"
#include "engine/compile/rates.hpp"
#include "engine/compile/sizes.hpp"
#include "engine/compile/sort.hpp"

namespace blockrun {

namespace {

// The run's step count N = round((t_final - t_start)/dt), refused when the step counter cannot
// hold it or the times t_start + k*dt cannot be told apart (docs/diagram-format.md#simulation).
long step_count(const Program& program, const Diagram& model, bool t_final_from_command_line) {
  const double t_start = program.t_start(), t_final = program.t_final(), dt = program.dt();
  const double steps = (t_final - t_start) / dt;
  const std::string t_final_text = "t_final = " + number_text(t_final) + (t_final_from_command_line ? " (--t-final)" : "");
  const std::string from = t_start != 0 ? " from t_start = " + number_text(t_start) : "";
  // 2^53: every step number is a double exactly, and N + 1 is still a long.
  constexpr double kMaxSteps = 9007199254740992.0;
  if (!(steps <= kMaxSteps)) {
    char count[32];
    std::snprintf(count, sizeof count, "%.3g", steps);
    throw Error(t_final_text + " and dt = " + number_text(dt) + " make " + count + " steps" + from +
                    ", more than the 2^53 (9007199254740992) a run can count",
                model.where("/simulation"), "use a larger dt or a smaller t_final");
  }
  // Near the grid's largest |t| doubles are `spacing` apart; t_start + k*dt rounds to them, by up
  // to a spacing for the product and the sum together, so a step shorter than 4 spacings could
  // give two steps the same time (or times out of order).
  const double largest = std::max(std::abs(t_start), std::abs(t_final));
  const double spacing = std::nextafter(largest, INFINITY) - largest;
  if (std::lround(steps) > 0 && dt < 4 * spacing)
    throw Error("dt = " + number_text(dt) + " is too small for times near t = " + number_text(largest) +
                    ": doubles there are " + number_text(spacing) + " apart, so the steps' times t_start + k*dt would not " +
                    "all be distinct",
                model.where("/simulation"),
                "use a dt of at least " + number_text(4 * spacing) + " (4 times that spacing), or times nearer 0");
  return std::lround(steps);
}

// What a block replacing another sees while it says its sizes (Program::set_parameters): the
// sizes the one it replaces was bound with, its outputs held to theirs.
class FixedSizes final : public SizeContext {
 public:
  FixedSizes(const Program& program, const ProgramBlock& old) : program_(program), old_(old) {}
  Size input(int i) const override { return BlockAccess::input_size(*old_.block, i); }
  bool input_known(int) const override { return true; }
  void set_output(int i, Size size) override {
    const Size was = BlockAccess::output_size(*old_.block, i);
    if (!(size == was))
      throw Error("the new parameter values change the size of its output '" + old_.block->output_port(i).name + "' from " +
                      was.str() + " to " + size.str() + "; compile again",
                  old_.where(), kCompileAgain);
  }
  std::string source_of(int i) const override {
    const auto [src, port] = old_.sources[i];
    const ProgramBlock& from = program_.blocks()[src];
    return "'" + from.path + "." + from.block->output_port(port).name + "'";
  }
  Error input_error(int i, const std::string& message, const std::string& hint = {}) const override {
    Where w = old_.where();
    w.port = old_.block->input_port(i).name;
    std::string m = message;
    if (m.find("(from ") == std::string::npos) m = "from " + source_of(i) + ": " + m;
    return Error(m, w, hint);
  }
  Error error(const std::string& message, const std::string& hint = {}) const override {
    return Error(message, old_.where(), hint);
  }

  static constexpr const char* kCompileAgain =
      "a compiled diagram keeps its signals' sizes, ports, states and sample times";

 private:
  const Program& program_;
  const ProgramBlock& old_;
};

// What of a block the compiled program is built around: its ports, and what it declared.
std::string structure_change(const Block& was, const Block& now) {
  if (was.input_count() != now.input_count()) return "its number of inputs";
  if (was.output_count() != now.output_count()) return "its number of outputs";
  for (int i = 0; i < was.input_count(); ++i)
    if (was.input_port(i).name != now.input_port(i).name || was.input_port(i).feedthrough != now.input_port(i).feedthrough)
      return "its input '" + was.input_port(i).name + "'";
  for (int o = 0; o < was.output_count(); ++o)
    if (was.output_port(o).name != now.output_port(o).name || was.output_port(o).from_state != now.output_port(o).from_state)
      return "its output '" + was.output_port(o).name + "'";
  if (was.has_state() != now.has_state() || was.is_sink() != now.is_sink() ||
      was.has_continuous_state() != now.has_continuous_state() || was.is_piecewise_constant() != now.is_piecewise_constant() ||
      was.has_continuous_form() != now.has_continuous_form() || was.has_time_events() != now.has_time_events() ||
      was.state_is_mode() != now.state_is_mode())
    return "what kind of block it is (state, sink, events)";
  return {};
}

// The values `options` sets, by name (the last one where a name is set twice).
std::map<std::string, Json> override_values(const CompileOptions& options) {
  std::map<std::string, Json> values;
  for (const auto& [name, value] : options.overrides) values[name] = value;
  return values;
}

// Whether two values are written alike: of the same JSON type, numbers bit for bit (0 and -0
// differ, as their inverses do; 3 and 3.0 are taken as different too).
bool written_alike(const Json& a, const Json& b) {
  if (a.type() != b.type()) return false;
  if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::memcmp(&x, &y, sizeof x) == 0;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!written_alike(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(), jt = b.begin(); it != a.end(); ++it, ++jt)
      if (it.key() != jt.key() || !written_alike(*it, *jt)) return false;
    return true;
  }
  return a == b;
}

// The names whose values differ between two sets of overrides (set in one and not the other included).
std::set<std::string> changed_names(const std::map<std::string, Json>& was, const std::map<std::string, Json>& now) {
  std::set<std::string> changed;
  for (const auto& [name, value] : was)
    if (const auto it = now.find(name); it == now.end() || !written_alike(it->second, value)) changed.insert(name);
  for (const auto& [name, value] : now)
    if (!was.count(name)) changed.insert(name);
  return changed;
}

}  // namespace

std::vector<int> Program::set_parameters(const Diagram& model, const Registry& registry, const CompileOptions& options) {
  if (!model.simulation) throw Error("the diagram has no 'simulation'", model.where());
  const SimulationSettings& sim = *model.simulation;
  if (sim.dt != dt_ || sim.t_start != t_start_) throw Error("set_parameters: not the diagram this program was compiled from", model.where());
  Program timing;  // the new t_final's step count, checked as compile checks it
  timing.dt_ = dt_;
  timing.t_start_ = t_start_;
  timing.t_final_ = options.t_final.value_or(sim.t_final);
  if (timing.t_final_ < t_start_)
    throw Error("t_final (" + number_text(timing.t_final_) + ") is before t_start (" + number_text(t_start_) + ")",
                model.where("/simulation"));
  const long steps = step_count(timing, model, options.t_final.has_value());

  // Every block made again first, the program changed only once they all fit; only those that
  // name a value changed since the last resolve (all of them for another diagram object).
  std::map<std::string, Json> overrides = override_values(options);
  const std::set<std::string> changed = changed_names(overrides_, overrides);
  const bool same_model = resolved_from_ == &model && resolved_with_ == &registry;
  std::vector<std::pair<int, std::unique_ptr<Block>>> replacements;
  for (ResolvedBlock& r : resolve_blocks(model, registry, options, dt_, same_model ? &changed : nullptr)) {
    if (r.flat >= static_cast<int>(position_of_flat_.size()))
      throw Error("set_parameters: not the diagram this program was compiled from", model.where());
    const int p = position_of_flat_[r.flat];
    const ProgramBlock& old = blocks_[p];
    if (r.sample.period != old.period_steps || r.sample.offset != old.offset_steps)
      throw Error("the new parameter values change its sample time from every " + std::to_string(old.period_steps) +
                      " steps (from step " + std::to_string(old.offset_steps) + ") to every " + std::to_string(r.sample.period) +
                      " steps (from step " + std::to_string(r.sample.offset) + "); compile again",
                  old.where(), FixedSizes::kCompileAgain);
    if (!r.info || r.params.same_values(old.block->params())) continue;
    std::unique_ptr<Block> block;
    try {
      block = r.info->make(r.params);
    } catch (const Error& e) {
      throw e.with_where(old.where());
    }
    if (const std::string change = structure_change(*old.block, *block); !change.empty())
      throw Error("the new parameter values change " + change + "; compile again", old.where(), FixedSizes::kCompileAgain);
    // As compile sets a block up: its period (flatten), its rate (rates), then its sizes.
    BlockAccess::set_period(*block, old.block->period());
    BlockAccess::set_continuous_rate(*block, old.continuous_rate);
    BlockAccess::set_locating_events(*block, old.block->locating_events());
    FixedSizes sizes(*this, old);
    block->infer_sizes(sizes);
    if (block->continuous_state_size() != old.state_size)
      throw Error("the new parameter values change its continuous state from " + std::to_string(old.state_size) + " to " +
                      std::to_string(block->continuous_state_size()) + " values; compile again",
                  old.where(), FixedSizes::kCompileAgain);
    if (block->locating_events() && block->zero_crossing_count() != old.block->zero_crossing_count())
      throw Error("the new parameter values change how many zero-crossing functions it watches; compile again", old.where(),
                  FixedSizes::kCompileAgain);
    // Then its buffers (arena): those of the block it replaces.
    Block& was = *old.block;
    for (int o = 0; o < block->output_count(); ++o)
      BlockAccess::bind_output(*block, o, BlockAccess::output_buffer(was, o), BlockAccess::output_size(was, o),
                               BlockAccess::output_used(was, o));
    for (int i = 0; i < block->input_count(); ++i)
      BlockAccess::bind_input(*block, i, BlockAccess::input_buffer(was, i), BlockAccess::input_size(was, i));
    BlockAccess::bind_continuous_state(*block, continuous_state_.data() + old.state_offset,
                                       state_derivatives_.data() + old.state_offset, old.state_size);
    replacements.emplace_back(p, std::move(block));
  }
  std::vector<int> replaced;
  for (auto& [p, block] : replacements) {
    blocks_[p].block = std::move(block);
    replaced.push_back(p);
  }
  t_final_ = timing.t_final_;
  steps_ = steps;
  seed_ = options.seed.value_or(sim.seed);
  overrides_ = std::move(overrides);
  resolved_from_ = &model;
  resolved_with_ = &registry;
  return replaced;
}

Program compile(const Diagram& model, const Registry& registry, const CompileOptions& options) {
  if (!model.simulation) throw Error("the diagram has no 'simulation'", model.where());
  const SimulationSettings& sim = *model.simulation;
  Program program;
  program.name_ = model.name;
  program.file_ = model.file;
  program.dt_ = sim.dt;
  program.t_start_ = sim.t_start;
  program.t_final_ = options.t_final.value_or(sim.t_final);
  program.seed_ = options.seed.value_or(sim.seed);
  if (program.t_final_ < program.t_start_)
    throw Error("t_final (" + number_text(program.t_final_) + ") is before t_start (" + number_text(program.t_start_) + ")",
                model.where("/simulation"));
  program.steps_ = step_count(program, model, options.t_final.has_value());
  program.overrides_ = override_values(options);
  program.resolved_from_ = &model;
  program.resolved_with_ = &registry;

  FlatDiagram diagram = flatten(model, registry, options, program.dt_);
  insert_input_points(diagram, options.input_points, options.file_input_points, program.dt_);
  std::vector<AlgebraicLoop> loops;  // solved ones (docs/diagram-format.md#algebraic-loops)
  // Loops first: they also leave sizes undecidable.
  const std::vector<int> order = sort_by_feedthrough(diagram, sim.solve_algebraic_loops ? &loops : nullptr);
  assign_rates(diagram, sim, program);  // before sizes: a block with two forms sizes the one it runs
  std::vector<int> loop_cut_sources;
  for (const AlgebraicLoop& loop : loops)
    for (const auto& [b, i] : loop.cuts) loop_cut_sources.push_back(diagram.blocks[b].sources[i].first);
  infer_sizes(diagram, loop_cut_sources);
  allocate(diagram, order, program);
  place_loop_cuts(program, std::move(loops));
  return program;
}

}  // namespace blockrun
