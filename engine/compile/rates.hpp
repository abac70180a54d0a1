// The rates pass (docs/diagram-format.md#31-continuous-time): the solver a diagram runs with, and which blocks are
// continuous-rate: with a solver other than `discrete`, every block without a sample_time (of
// its own or from an enclosing Subsystem) that is not a sink and has no discrete state. Their
// outputs are recomputed at the solver's times; every other block is discrete (docs/diagram-format.md#3-time-and-execution-order) and holds
// its outputs between its hits.
#pragma once

#include "engine/compile/flat_diagram.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"

namespace blockrun {

// Resolves `auto` (ode45 with continuous state or a PID or TransportDelay without sample_time,
// else discrete) into program's solver, marks the continuous-rate blocks, and refuses: continuous
// state under `discrete`, a continuous block with a sample_time, and tolerances given to a
// diagram that turns out to have no continuous state.
void assign_rates(FlatDiagram& diagram, const SimulationSettings& simulation, Program& program);

}  // namespace blockrun
