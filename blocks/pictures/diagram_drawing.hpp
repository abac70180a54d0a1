// Pictures of a diagram itself (`blockrun --draw`, and the report page's diagram) through
// Graphviz's dot (package graphviz): blocks as records with name, type, named ports, key
// parameters and sample time, filled by family; links port to port, subsystems as clusters with
// their Inport / Outport blocks.
#pragma once

#include <filesystem>
#include <string>

#include "engine/load/diagram.hpp"
#include "engine/registry.hpp"

namespace blockrun {

class Program;

// Writes DIR/<diagram name>.svg and .png, the name made one file name (file_name_of). Returns the svg.
std::filesystem::path draw_diagram(const Diagram& diagram, const Registry& registry,
                                   const std::filesystem::path& out_dir);

// The Graphviz text draw_diagram renders: each block a node named by its path ("jac/inv"), with
// the compiled program's exact ports when `program` is given.
std::string diagram_dot(const Diagram& diagram, const Registry& registry, const Program* program);

// The picture as inline SVG (no XML prolog), or "" when dot is not installed.
std::string diagram_svg(const Diagram& diagram, const Registry& registry, const Program& program);

}  // namespace blockrun
