#include "engine/compile/program.hpp"

namespace blockrun {

std::vector<std::string> Program::execution_order() const {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const ProgramBlock& b = blocks_[i];
    std::string line = std::to_string(i + 1) + ". " + b.path + " (" + b.type + ")";
    if (b.period_steps != 1 || b.offset_steps != 0)
      line += ", every " + std::to_string(b.period_steps) + " steps from step " + std::to_string(b.offset_steps);
    if (b.continuous_rate) line += ", continuous-rate";
    if (b.state_size > 0)
      line += ", " + std::to_string(b.state_size) + " continuous state" + (b.state_size == 1 ? "" : "s");
    for (int out = 0; out < b.block->output_count(); ++out)
      line += ", " + b.block->output_port(out).name + " " + BlockAccess::output_size(*b.block, out).str();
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

std::string Program::solver_description() const {
  std::vector<std::string> details;
  if (!solver_choice_.empty()) details.push_back(solver_choice_);
  if (solver_.name == "ode45" || solver_.name == "cvode")
    details.push_back("rtol " + number_text(solver_.rtol) + ", atol " + number_text(solver_.atol) + ", max_step " +
                      number_text(solver_.max_step));
  std::string text = solver_.name;
  if (!details.empty()) text += " (" + join(details, "; ") + ")";
  const std::size_t states = continuous_state_.size();
  if (states > 0) text += ", " + std::to_string(states) + " continuous state" + (states == 1 ? "" : "s");
  return text;
}

const ProgramBlock* Program::find(const std::string& path) const {
  for (const auto& b : blocks_)
    if (b.path == path) return &b;
  return nullptr;
}

}  // namespace blockrun
