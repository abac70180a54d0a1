// compile(): the passes of engine/compile/flat_diagram.hpp, in order. Each is in a file of its name.
#include <algorithm>
#include <cmath>
#include <cstdio>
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

}  // namespace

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

  FlatDiagram diagram = flatten(model, registry, options, program.dt_);
  insert_input_points(diagram, options.input_points, program.dt_);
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
