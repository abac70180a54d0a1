// Pictures of a run and of a diagram (spec section 6: --plot, --draw).
#pragma once

#include <filesystem>
#include <vector>

#include "engine/log.hpp"
#include "engine/model.hpp"
#include "engine/registry.hpp"

namespace blockrun {

// Draws every log as a Scope would: DIR/<name>.png and .svg. Returns the files written.
std::vector<std::filesystem::path> plot_logs(const LogBook& logs, const std::filesystem::path& out_dir);

// Writes DIR/<diagram name>.svg: blocks with names and types, ports, links, subsystems as clusters.
std::filesystem::path draw_diagram(const DiagramModel& model, const Registry& registry,
                                   const std::filesystem::path& out_dir);

}  // namespace blockrun
