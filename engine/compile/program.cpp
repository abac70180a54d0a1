#include "engine/compile/program.hpp"

#include <cstdlib>

#include <cmath>

namespace blockrun {

void CompileOptions::set(std::string_view assignment) {
  const std::string text(assignment);
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("--set needs NAME=VALUE, found '" + text + "'");
  const std::string name = text.substr(0, eq), written = text.substr(eq + 1);
  Json value = Json::parse(written, nullptr, false);
  if (value.is_discarded()) {
    char* end = nullptr;
    const double number = std::strtod(written.c_str(), &end);
    if (!written.empty() && *end == '\0' && !std::isfinite(number))
      throw Error("--set " + name + ": " + written + " is not a finite number",
                  {}, "write infinity as inf, and only where a limit is meant");
    value = written;  // not JSON: an expression such as 2*pi, or a string such as trapezoidal
  }
  overrides.emplace_back(name, std::move(value));
}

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
  if (const SolverKind* kind = find_solver(solver_.name); kind && kind->step == SolverKind::Step::Variable)
    details.push_back("rtol " + number_text(solver_.rtol) + ", atol " + number_text(solver_.atol) + ", max_step " +
                      number_text(solver_.max_step) + (locates_events_ ? "; events located" : "; zero_crossing off"));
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
