// Plots through Debian's gnuplot. Chosen over a renderer of our own (and over matplotlib, which
// would pull Python into a C++ tool's run) because it is small, packaged everywhere,
// script-driven and produces PNG and SVG with decent text; blockrun only writes its input files
// and checks its exit status.
#include "blocks/pictures/plot.hpp"

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "engine/error.hpp"
#include "blocks/pictures/external_programs.hpp"
#include "blocks/pictures/thinning.hpp"

namespace fs = std::filesystem;

namespace blockrun {
namespace pictures {

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

Layout layout_from_json(const nlohmann::ordered_json& value, int signals) {
  Layout layout;
  if (value.is_string()) {
    const std::string s = value.get<std::string>();
    if (s == "panels") return layout;
    if (s == "overlay") {
      layout.kind = Layout::Kind::Overlay;
      return layout;
    }
    throw Error("'" + s + "' is not a layout", {}, did_you_mean(s, {"panels", "overlay"}) + " (or [rows, cols])");
  }
  if (value.is_array() && value.size() == 2 && value[0].is_number_integer() && value[1].is_number_integer()) {
    layout.kind = Layout::Kind::Grid;
    layout.rows = value[0].get<int>();
    layout.cols = value[1].get<int>();
    if (layout.rows < 1 || layout.cols < 1) throw Error("a layout [rows, cols] needs rows and cols >= 1");
    if (layout.rows * layout.cols < signals)
      throw Error("a layout of " + std::to_string(layout.rows) + " x " + std::to_string(layout.cols) + " panels has no room for " +
                      std::to_string(signals) + " signals",
                  {}, "use more rows or columns, or \"overlay\"");
    return layout;
  }
  throw Error("expected \"panels\", \"overlay\" or [rows, cols], found " + value.dump());
}

std::string unit_of(const std::string& label) {
  const auto open = label.rfind('[');
  const auto close = label.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return "";
  return label.substr(open + 1, close - open - 1);
}

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The label without its unit: "x [m]" -> "x".
std::string name_of(const std::string& label) {
  const auto open = label.rfind('[');
  if (open == std::string::npos || unit_of(label).empty()) return label;
  std::string s = label.substr(0, open);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? label : s;
}

std::string axis_label(const std::string& label, bool log_scale) {
  if (!log_scale) return label;
  const std::string unit = unit_of(label);
  std::string text = "|";
  text += name_of(label);
  text += '|';
  if (!unit.empty()) {
    text += " [";
    text += unit;
    text += ']';
  }
  return text;
}

std::string label_of(const PlotStyle& style, int signal) {
  if (signal < static_cast<int>(style.labels.size())) return style.labels[signal];
  return std::string("y") + std::to_string(signal + 1);
}

// The data file: one block per signal (gnuplot's `index i`), thinned for drawing, |u| with
// zeros as gaps on a log axis. Returns, per signal, whether anything is left to draw.
std::vector<bool> write_plot_data(const Eigen::MatrixXd& log, const PlotStyle& style, const fs::path& file) {
  const int signals = std::max(0, static_cast<int>(log.cols()) - 1);
  std::vector<bool> has_points(signals, false);
  errno = 0;
  std::ofstream data(file);
  for (int s = 0; s < signals; ++s) {
    Eigen::VectorXd y = log.col(s + 1);
    if (style.log_scale) {
      for (Eigen::Index i = 0; i < y.size(); ++i)
        y[i] = (std::isfinite(y[i]) && y[i] != 0) ? std::abs(y[i]) : std::nan("");  // log(0): a gap
    }
    data << "# " << (s < static_cast<int>(style.labels.size()) ? style.labels[s] : "") << "\n";
    for (long i : thin_indices(y, style.max_points)) {
      data << number(log(i, 0)) << ' ' << number(y[i]) << '\n';
      if (std::isfinite(y[i])) has_points[s] = true;
    }
    data << "\n\n";
  }
  data.close();
  if (!data) throw write_failure(file.string(), "the plot's data", errno);
  return has_points;
}

// The figure: one panel (overlay) or a grid of panels, and its size in pixels.
struct Figure {
  bool overlay = true;
  int rows = 1, cols = 1;
  int width = 900, height = 500;
};

Figure figure_for(const PlotStyle& style, int signals) {
  Figure f;
  f.overlay = style.layout.kind == Layout::Kind::Overlay || signals <= 1;
  if (!f.overlay) {
    if (style.layout.kind == Layout::Kind::Grid) {
      f.rows = style.layout.rows;
      f.cols = style.layout.cols;
    } else {
      f.rows = signals;
    }
  }
  f.width = std::max(900, 460 * f.cols);
  f.height = f.overlay ? 500 : std::max(420, 210 * f.rows + 70);
  return f;
}

// The settings every panel shares: the time range, grid, legend, margins and y format. A log
// of one time only is drawn as points around it.
std::string common_settings(const Eigen::MatrixXd& log, const PlotStyle& style) {
  const double t0 = log.rows() > 0 ? log(0, 0) : 0.0;
  const double t1 = log.rows() > 0 ? log(log.rows() - 1, 0) : 1.0;
  std::ostringstream out;
  if (t1 > t0) out << "set xrange [" << number(t0) << ":" << number(t1) << "]\n";
  else out << "set xrange [" << number(t0 - 0.5) << ":" << number(t0 + 0.5) << "]\n";
  out << plot_look();
  // The legend sits right of the plot, never over the data; a fixed margin keeps panels aligned.
  std::size_t longest = 4;
  for (const auto& l : style.labels) longest = std::max(longest, l.size());
  out << "set rmargin " << std::min<std::size_t>(40, longest + 9) << "\n";
  out << "set offsets 0, 0, graph 0.05, graph 0.05\n";
  if (style.log_scale) out << "set logscale y\nset format y '%.0e'\n";
  else out << "set format y '%g'\n";
  return out.str();
}

std::string line_style(const Eigen::MatrixXd& log) {
  const bool one_time = !(log.rows() > 0 && log(log.rows() - 1, 0) > log(0, 0));
  return one_time ? "linespoints pt 7 ps 0.8" : "lines";
}

// The y axis label of an overlay: the signal's own for one signal, else the unit they share.
std::string overlay_ylabel(const PlotStyle& style, int signals) {
  if (signals == 1) return axis_label(label_of(style, 0), style.log_scale);
  const std::string unit = unit_of(label_of(style, 0));
  for (int s = 1; s < signals; ++s)
    if (unit_of(label_of(style, s)) != unit) return style.log_scale ? "|u|" : "";
  if (unit.empty()) return style.log_scale ? "|u|" : "";
  return style.log_scale ? "|u| [" + unit + "]" : "[" + unit + "]";
}

std::string overlay_commands(const PlotStyle& style, int signals, const std::vector<bool>& has_points,
                             const std::string& lines) {
  std::ostringstream out;
  out << "set title " << gnuplot_string(style.title) << " font ',13'\n";
  out << "set xlabel " << gnuplot_string(style.xlabel) << "\n";
  out << "set ylabel " << gnuplot_string(overlay_ylabel(style, signals)) << "\n";
  std::vector<std::string> parts;
  for (int s = 0; s < signals; ++s)
    if (has_points[s])
      parts.push_back("'data.dat' index " + std::to_string(s) + " using 1:2 with " + lines + " lw 1.5 title " +
                      gnuplot_string(label_of(style, s)));
  if (parts.empty()) {
    out << "set yrange [1e-16:1]\nset label 1 'no nonzero finite values to draw' at graph 0.5, graph 0.5 center\n";
    out << "plot 1/0 notitle\n";
    return out.str();
  }
  out << plot_command(parts);
  return out.str();
}

std::string panel_commands(const PlotStyle& style, const Figure& figure, int signals, const std::vector<bool>& has_points,
                           const std::string& lines) {
  std::ostringstream out;
  out << "set multiplot layout " << figure.rows << "," << figure.cols << " title " << gnuplot_string(style.title)
      << " font ',13'\n";
  out << "set tmargin 1.5\nset lmargin 12\n";
  for (int s = 0; s < signals; ++s) {
    const int row = s / figure.cols;
    const bool bottom = row == figure.rows - 1 || s + figure.cols >= signals;
    out << "set xlabel " << gnuplot_string(bottom ? style.xlabel : "") << "\n";
    out << "set ylabel " << gnuplot_string(axis_label(label_of(style, s), style.log_scale)) << "\n";
    if (has_points[s]) {
      out << "unset label 1\nset autoscale y\n";
      out << "plot 'data.dat' index " << s << " using 1:2 with " << lines << " lw 1.5 lc " << (s % 8) + 1
          << " title " << gnuplot_string(label_of(style, s)) << "\n";
    } else {
      out << "set yrange [1e-16:1]\nset label 1 'all zero (or not finite): nothing to draw on a log axis' at graph 0.5, "
             "graph 0.5 center\n";
      out << "plot 1/0 title " << gnuplot_string(label_of(style, s)) << "\n";
    }
  }
  out << "unset multiplot\n";
  return out.str();
}

}  // namespace

std::vector<fs::path> draw_plot(const Eigen::MatrixXd& log, const PlotStyle& style, const fs::path& out_dir,
                                const std::string& stem) {
  const std::string what = "the plot '" + stem + "'";
  const fs::path gnuplot = require_program("gnuplot", "gnuplot-nox", what);
  const int signals = std::max(0, static_cast<int>(log.cols()) - 1);
  TempDir tmp;
  fs::create_directories(out_dir);
  const std::vector<bool> has_points = write_plot_data(log, style, tmp.path() / "data.dat");
  const Figure figure = figure_for(style, signals);
  const std::string lines = line_style(log);
  const std::string body = common_settings(log, style) + (figure.overlay ? overlay_commands(style, signals, has_points, lines)
                                                                          : panel_commands(style, figure, signals, has_points, lines));
  return render_gnuplot(gnuplot, tmp.path(), body, figure.width, figure.height, out_dir, stem, what);
}

std::string plot_command(const std::vector<std::string>& parts) {
  std::string command = "plot ";
  for (std::size_t i = 0; i < parts.size(); ++i) command += (i ? ", \\\n     " : "") + parts[i];
  return command + "\n";
}

std::string plot_look() {
  return "set grid lc rgb '#d8d8d8'\nset border lc rgb '#404040'\nset key outside right top box lc rgb '#c0c0c0'\n";
}

// The script: the same figure drawn twice, to the PNG and to the SVG.
std::vector<fs::path> render_gnuplot(const fs::path& gnuplot, const fs::path& work_dir, const std::string& body, int width,
                                     int height, const fs::path& out_dir, const std::string& stem, const std::string& what) {
  const fs::path png = out_dir / (stem + ".png");
  const fs::path svg = out_dir / (stem + ".svg");
  {
    errno = 0;
    std::ofstream script(work_dir / "plot.gp");
    script << "# drawn by blockrun for " << stem << "\nset encoding utf8\n";
    script << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'DejaVu Sans,10'\n";
    script << "set output " << gnuplot_string(fs::absolute(png).string()) << "\n" << body << "unset output\n";
    script << "reset\nset terminal svg noenhanced size " << width << "," << height
           << " dynamic font 'DejaVu Sans,10' background '#ffffff'\n";
    script << "set output " << gnuplot_string(fs::absolute(svg).string()) << "\n" << body << "unset output\n";
    script.close();
    if (!script) throw write_failure((work_dir / "plot.gp").string(), "gnuplot's script", errno);
  }
  run_program(gnuplot, {"plot.gp"}, work_dir, what);
  for (const fs::path& picture : {png, svg}) expect_written_to_end(picture, "the picture");
  return {png, svg};
}

// ---------------------------------------------------------------------------------------------
// Which logs Scopes drew

namespace {
std::mutex drawn_mutex;
std::set<const Log*>& drawn() {
  static std::set<const Log*> set;
  return set;
}
}  // namespace

void note_drawn(const Log* log) {
  std::lock_guard lock(drawn_mutex);
  drawn().insert(log);
}
void forget_drawn(const Log* log) {
  std::lock_guard lock(drawn_mutex);
  drawn().erase(log);
}
bool was_drawn(const Log* log) {
  std::lock_guard lock(drawn_mutex);
  return drawn().count(log) > 0;
}

}  // namespace pictures

std::vector<fs::path> plot_logs(const LogBook& logs, const fs::path& out_dir) {
  std::vector<fs::path> written;
  std::vector<const Log*> todo;
  for (const auto& name : logs.names()) {
    const Log& log = logs.get(name);
    if (!pictures::was_drawn(&log)) todo.push_back(&log);
  }
  if (todo.empty()) return written;
  pictures::require_program("gnuplot", "gnuplot-nox", "--plot");
  for (const Log* log : todo) {
    pictures::PlotStyle style;
    style.title = log->name();
    style.labels = log->labels();
    const auto files = pictures::draw_plot(log->matrix(), style, out_dir, log->name());
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

}  // namespace blockrun
