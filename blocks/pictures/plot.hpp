// Plots of logs (Scope, `blockrun --plot`, docs/diagram-format.md#44-sinks and #6-running-blockrun) through Debian's gnuplot (package
// gnuplot-nox): blockrun writes a data file and a script into a temporary folder and runs gnuplot
// on them, which draws DIR/<name>.png and DIR/<name>.svg with decent text.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/run/log.hpp"

namespace blockrun {

// Draws every log as a Scope would: DIR/<name>.png and .svg. Returns the files written. Logs a
// Scope has drawn already in this run are left alone (their pictures keep the Scope's settings).
std::vector<std::filesystem::path> plot_logs(const LogBook& logs, const std::filesystem::path& out_dir);

namespace pictures {

// How a Scope lays out its signals.
struct Layout {
  enum class Kind { Panels, Overlay, Grid } kind = Kind::Panels;
  int rows = 0, cols = 0;  // Grid only
};
// Reads a `layout` parameter: "panels" | "overlay" | [rows, cols]; throws Error(message) otherwise.
Layout layout_from_json(const nlohmann::ordered_json& value, int signals);

struct PlotStyle {
  std::string title;
  std::vector<std::string> labels;  // one per column after t
  Layout layout;
  bool log_scale = false;
  std::string xlabel = "t [s]";
  long max_points = 4000;           // per series, for drawing (min/max kept per bucket)
};

// Draws a log (rows [t, values...]) to out_dir/<stem>.png and .svg with gnuplot; returns both.
std::vector<std::filesystem::path> draw_plot(const Eigen::MatrixXd& log, const PlotStyle& style,
                                             const std::filesystem::path& out_dir, const std::string& stem);

// Runs `gnuplot` (a path from require_program) on `body`, commands that read their data from files
// in `work_dir` (a TempDir's), twice: to out_dir/<stem>.png and out_dir/<stem>.svg, width x height
// pixels, with the script left in work_dir as plot.gp. Returns both files.
std::vector<std::filesystem::path> render_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& work_dir,
                                                  const std::string& body, int width, int height,
                                                  const std::filesystem::path& out_dir, const std::string& stem,
                                                  const std::string& what);

// The look every plot shares, as gnuplot commands: a light grid, a dark border, the legend in a
// box right of the plot.
std::string plot_look();

// gnuplot's plot command over `parts` ("'data.dat' index 0 using 1:2 ..."), one a line.
std::string plot_command(const std::vector<std::string>& parts);

// 'text' as a gnuplot single-quoted string.
std::string gnuplot_string(const std::string& text);

// The unit of a label such as "x [m]" ("m"), or "".
std::string unit_of(const std::string& label);

// Scopes tell plot_logs which logs they have drawn in the current run.
void note_drawn(const Log* log);
void forget_drawn(const Log* log);
bool was_drawn(const Log* log);

}  // namespace pictures
}  // namespace blockrun
