// compile(): the passes of engine/compile/flat_diagram.hpp, in order. Each is in a file of its name.
#include <cmath>

#include "engine/compile/arena.hpp"
#include "engine/compile/flatten.hpp"
#include "engine/compile/program.hpp"
#include "engine/compile/rates.hpp"
#include "engine/compile/sizes.hpp"
#include "engine/compile/sort.hpp"

namespace blockrun {

Program compile(const DiagramModel& model, const Registry& registry, const CompileOptions& options) {
  if (!model.simulation) throw Error("the diagram has no 'simulation'", model.where());
  const SimulationModel& sim = *model.simulation;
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
  program.steps_ = std::lround((program.t_final_ - program.t_start_) / program.dt_);

  FlatDiagram diagram = flatten(model, registry, options, program.dt_);
  const std::vector<int> order = sort_by_feedthrough(diagram);  // loops first: they also leave sizes undecidable
  assign_rates(diagram, sim, program);  // before sizes: a block with two forms sizes the one it runs
  infer_sizes(diagram);
  allocate(diagram, order, program);
  return program;
}

}  // namespace blockrun
