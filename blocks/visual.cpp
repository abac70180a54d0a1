#include "blocks/visual.hpp"

namespace blockrun {

std::vector<std::filesystem::path> plot_logs(const LogBook&, const std::filesystem::path&) {
  throw Error("--plot is not available in this build yet");
}

std::filesystem::path draw_diagram(const DiagramModel&, const Registry&, const std::filesystem::path&) {
  throw Error("--draw is not available in this build yet");
}

}  // namespace blockrun
