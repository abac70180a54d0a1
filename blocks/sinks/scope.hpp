#pragma once

#include "blocks/sinks/to_workspace.hpp"
#include "blocks/pictures/plot.hpp"
#include "blocks/pictures/external_programs.hpp"

namespace blockrun::blocks {

// Scope (in ->), docs/diagram-format.md#44-sinks: a ToWorkspace (same CSV log, same `labels` and `decimation`) that is
// also drawn with gnuplot when the run ends, also after a failed run (what was recorded):
// DIR/<name>.png and DIR/<name>.svg, time on the x axis.
//   layout: "panels" (default: one panel per component, stacked, sharing the time axis) |
//           "overlay" (every component in one panel) | [rows, cols] (a grid of panels, filled
//           row by row).
//   title:  the figure's title (default: the block's name).
//   labels: legend and y-axis labels; a unit in brackets ("x [m]") is kept on the axis.
//   log_scale: plots |u| on a logarithmic y axis (tracking errors); zeros (log 0 = -inf) and
//           non-finite values are gaps, and a panel with nothing left says so.
// Drawing thins each series to at most ~4000 points (min and max per bucket, so spikes stay);
// the CSV stays complete. Without an out dir (library API without out_dir) it only logs.
// gnuplot is looked for at the start of a run with an out dir, so its absence is a refusal
// before the first step, not a failure after a long run.
class Scope : public ToWorkspace {
 public:
  static BlockInfo info();
  explicit Scope(const Params& params);
  ~Scope() override;

  void infer_sizes(SizeContext& sizes) override;
  void start(RunSetup& setup) override;
  void finish(const RunEnd& end) override;

 private:
  std::string log_name_;
  std::optional<std::filesystem::path> out_dir_;
  std::string title_;
  nlohmann::ordered_json layout_json_;
  pictures::Layout layout_;
  bool log_scale_ = false;
  Where layout_where_;
  Params params_;
};

}  // namespace blockrun::blocks
