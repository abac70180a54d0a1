// The first compile pass: a Diagram (subsystems nested, as written) to a FlatDiagram.
// Each subsystem instance gets its own parameter scope (its `parameters`, values passed down,
// `--set` at the top level); every real block is constructed from its resolved parameters with
// its sample time in steps; every link is resolved through subsystem ports to the real block
// output that drives each input. Refuses unknown ports, unconnected inputs, inputs with two
// sources, misplaced Inports and Outports.
#pragma once

#include <set>
#include <string>

#include "engine/compile/flat_diagram.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/registry.hpp"

namespace blockrun {

FlatDiagram flatten(const Diagram& diagram, const Registry& registry, const CompileOptions& options, double dt);

// A real block as flatten would construct it: its index in FlatDiagram::blocks, its type, its
// resolved parameters and its sample time (for a block the engine adds, its sample time alone).
struct ResolvedBlock {
  int flat = -1;
  const BlockInfo* info = nullptr;  // null: a block the engine adds (an enabled subsystem's gate)
  Params params;
  SampleTime sample;
};

// The walk of flatten for a diagram compiled before (Program::set_parameters): every real block's
// parameters and sample time under `options`, in listing order, with no block constructed and no
// link followed. With `changed` (the top-level parameters whose values differ from those the
// blocks were last resolved with), only the blocks whose parameters or sample time name one of
// them, directly or through other parameters and the values subsystems pass down; the scopes are
// still built and checked whole, so a refused value is refused as before.
std::vector<ResolvedBlock> resolve_blocks(const Diagram& diagram, const Registry& registry, const CompileOptions& options,
                                          double dt, const std::set<std::string>* changed = nullptr);

}  // namespace blockrun
