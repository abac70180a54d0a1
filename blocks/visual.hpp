// Pictures of a run and of a diagram (spec sections 4.4 and 6: Scope, ArmAnimation, --plot, --draw).
//
// blockrun draws nothing itself: it writes data and script files into a temporary folder and runs
// Debian's tools on them at the end of a run, gnuplot for plots and animations (package
// gnuplot-nox or gnuplot), Graphviz's dot for diagrams (package graphviz), ffmpeg for mp4
// (package ffmpeg). A run without --plot, --draw, Scope or ArmAnimation needs none of them; a
// diagram that needs one that is absent is refused before its first step with the program's name
// and the package to install.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/log.hpp"
#include "engine/model.hpp"
#include "engine/registry.hpp"

namespace blockrun {

// Draws every log as a Scope would: DIR/<name>.png and .svg. Returns the files written. Logs a
// Scope has drawn already in this run are left alone (their pictures keep the Scope's settings).
std::vector<std::filesystem::path> plot_logs(const LogBook& logs, const std::filesystem::path& out_dir);

// Writes DIR/<diagram name>.svg and .png: blocks as records with name, type and named ports,
// links port to port, subsystems as clusters with their Inport / Outport blocks. Returns the svg.
std::filesystem::path draw_diagram(const DiagramModel& model, const Registry& registry,
                                   const std::filesystem::path& out_dir);

class Program;
// The Graphviz text draw_diagram renders: each block a node named by its path ("jac/inv"), with
// the compiled program's exact ports when `program` is given.
std::string diagram_dot(const DiagramModel& model, const Registry& registry, const Program* program);

namespace visual {

// The absolute path of `program` found on PATH, or an Error: "gnuplot is not installed (needed
// for <why>): install it with `apt-get install <package>`".
std::filesystem::path require_program(const std::string& program, const std::string& package, const std::string& why);

// A fresh folder under the system's temporary folder, removed with everything in it when the
// object goes (kept if keep() was called or BLOCKRUN_KEEP_TEMP is set, to look at the scripts).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

// Runs `program` (a path from require_program) with `args`, in `dir`; its output goes to
// dir/<name of program>.log. A non-zero exit status throws an Error quoting the last lines.
void run_program(const std::filesystem::path& program, const std::vector<std::string>& args,
                 const std::filesystem::path& dir, const std::string& what);

// 'text' as a gnuplot single-quoted string.
std::string gnuplot_string(const std::string& text);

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

// Indices of at most ~max_points samples of y (n samples) that keep its shape: all of them when
// n <= max_points, else the first and last and, in each of max_points/2 buckets, the minimum and
// the maximum in time order (NaNs are kept, so gaps stay gaps).
std::vector<long> thin_indices(const Eigen::Ref<const Eigen::VectorXd>& y, long max_points);

// The unit of a label such as "x [m]" ("m"), or "".
std::string unit_of(const std::string& label);

// Scopes tell plot_logs which logs they have drawn in the current run.
void note_drawn(const Log* log);
void forget_drawn(const Log* log);
bool was_drawn(const Log* log);

}  // namespace visual
}  // namespace blockrun
