#include "engine/compile/rates.hpp"

#include <vector>

namespace blockrun {

void assign_rates(FlatDiagram& diagram, const SimulationSettings& simulation, Program& program) {
  const FlatBlock* continuous = nullptr;
  const FlatBlock* continuous_form = nullptr;  // a PID or TransportDelay without sample_time
  for (const FlatBlock& f : diagram.blocks) {
    if (!continuous_form && f.block->has_continuous_form() && !f.sample_given) continuous_form = &f;
    if (!f.block->has_continuous_state()) continue;
    if (!continuous) continuous = &f;
    if (f.sample_given)
      throw Error("block has continuous state, so it cannot take a sample_time (its own or its subsystem's)", f.where(),
                  f.type == "Integrator" ? "for a sampled integrator use DiscreteIntegrator" : "take it out of the sampled subsystem");
  }
  SolverOptions& solver = program.solver_;
  solver.name = simulation.solver;
  // `auto` takes ode45 for continuous state, and for a block that has a continuous form and no
  // sample_time, as Simulink does (docs/diagram-format.md#the-solvers).
  if (solver.name == "auto") {
    solver.name = continuous || continuous_form ? "ode45" : "discrete";
    program.solver_choice_ =
        continuous        ? "auto: '" + continuous->path + "' (" + continuous->type + ") has continuous state"
        : continuous_form ? "auto: '" + continuous_form->path + "' (" + continuous_form->type +
                                ") has no sample_time, so it takes its continuous form"
                          : "auto: no block has continuous state";
  }
  if (continuous && solver.name == "discrete")
    throw Error("'" + continuous->path + "' (" + continuous->type + ") has continuous state, which the solver 'discrete' "
                "cannot integrate",
                simulation.solver_where,
                "choose one of the solvers " + solver_names(SolverKind::Step::Fixed) + " (fixed step) or " +
                    solver_names(SolverKind::Step::Variable) + " (variable step)");
  if (!continuous && solver.name == "discrete" && (simulation.rtol || simulation.atol || simulation.max_step))
    throw Error("rtol, atol and max_step have no use: the diagram has no continuous state", simulation.tolerance_where,
                "remove them");
  solver.rtol = simulation.rtol.value_or(1e-6);
  solver.atol = simulation.atol.value_or(1e-8);
  solver.max_step = simulation.max_step.value_or(simulation.dt);
  program.max_consecutive_events_ = simulation.max_consecutive_events;
  if (solver.name == "discrete") return;
  const bool locating = simulation.zero_crossing && find_solver(solver.name)->step == SolverKind::Step::Variable;
  program.locates_events_ = locating;
  // Blocks inside a triggered subsystem run only at its events: never continuous-rate.
  std::vector<char> triggered(diagram.blocks.size(), 0);
  for (const FlatGroup& g : diagram.groups)
    if (g.trigger)
      for (int b = g.gate + 1; b < g.end; ++b) triggered[b] = 1;
  for (std::size_t b = 0; b < diagram.blocks.size(); ++b) {
    FlatBlock& f = diagram.blocks[b];
    f.continuous_rate = !triggered[b] && !f.sample_given && !f.block->is_sink() &&
                        (!f.block->has_state() || f.block->has_continuous_form() || (locating && f.block->state_is_mode()));
    BlockAccess::set_continuous_rate(*f.block, f.continuous_rate);
    BlockAccess::set_locating_events(*f.block, locating && f.continuous_rate);
  }
}

}  // namespace blockrun
