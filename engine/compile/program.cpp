#include "engine/compile/program.hpp"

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

}  // namespace blockrun
