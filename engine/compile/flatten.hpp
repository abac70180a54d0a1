// The first compile pass: a Diagram (subsystems nested, as written) to a FlatDiagram.
// Each subsystem instance gets its own parameter scope (its `parameters`, values passed down,
// `--set` at the top level); every real block is constructed from its resolved parameters with
// its sample time in steps; every link is resolved through subsystem ports to the real block
// output that drives each input. Refuses unknown ports, unconnected inputs, inputs with two
// sources, misplaced Inports and Outports.
#pragma once

#include "engine/compile/flat_diagram.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/registry.hpp"

namespace blockrun {

FlatDiagram flatten(const Diagram& diagram, const Registry& registry, const CompileOptions& options, double dt);

}  // namespace blockrun
