// Pictures through Debian's tools: gnuplot for plots, Graphviz's dot for diagrams. Chosen over a
// renderer of our own (and over matplotlib, which would pull Python into a C++ tool's run) because
// both are small, packaged everywhere, script-driven and produce PNG and SVG with decent text;
// blockrun only writes their input files and checks their exit status.
#include "blocks/visual.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "engine/error.hpp"
#include "engine/program.hpp"

namespace fs = std::filesystem;

namespace blockrun {
namespace visual {

// ---------------------------------------------------------------------------------------------
// Running external programs

fs::path require_program(const std::string& program, const std::string& package, const std::string& why) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  throw Error(program + " is not installed (needed for " + why + "; not found on PATH)", {},
              "install it with `apt-get install " + package + "`");
}

TempDir::TempDir() {
  std::string pattern = (fs::temp_directory_path() / "blockrun-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("cannot make a temporary folder under " + fs::temp_directory_path().string());
  path_ = pattern;
  keep_ = std::getenv("BLOCKRUN_KEEP_TEMP") != nullptr;  // for looking at the scripts
}

TempDir::~TempDir() {
  if (keep_) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string last_lines(const fs::path& file, int count) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  const std::size_t from = lines.size() > static_cast<std::size_t>(count) ? lines.size() - count : 0;
  std::string out;
  for (std::size_t i = from; i < lines.size(); ++i) out += (out.empty() ? "" : "\n    ") + lines[i];
  return out;
}

}  // namespace

void run_program(const fs::path& program, const std::vector<std::string>& args, const fs::path& dir,
                 const std::string& what) {
  const fs::path log = dir / (program.filename().string() + ".log");
  std::string command = "cd " + shell_quote(dir.string()) + " && " + shell_quote(program.string());
  for (const auto& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  command += " >>" + shell_quote(log.string()) + " 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  if (status == -1) throw Error("cannot start " + program.string() + " (for " + what + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string code = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status)) : "a signal";
    throw Error(program.filename().string() + " failed with " + code + " while drawing " + what + ":\n    " +
                last_lines(log, 6));
  }
}

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

// ---------------------------------------------------------------------------------------------
// Plots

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

std::vector<long> thin_indices(const Eigen::Ref<const Eigen::VectorXd>& y, long max_points) {
  const long n = y.size();
  std::vector<long> out;
  if (n <= max_points || max_points < 4) {
    out.resize(n);
    for (long i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  const long buckets = max_points / 2 - 1;
  out.reserve(max_points + 2);
  out.push_back(0);
  for (long b = 0; b < buckets; ++b) {
    const long from = 1 + (n - 2) * b / buckets;
    const long to = 1 + (n - 2) * (b + 1) / buckets;  // exclusive
    long lo = -1, hi = -1, nan = -1;
    for (long i = from; i < to; ++i) {
      if (std::isnan(y[i])) {
        if (nan < 0) nan = i;
        continue;
      }
      if (lo < 0 || y[i] < y[lo]) lo = i;
      if (hi < 0 || y[i] > y[hi]) hi = i;
    }
    std::set<long> keep;
    for (long i : {lo, hi, nan})
      if (i >= 0) keep.insert(i);
    out.insert(out.end(), keep.begin(), keep.end());
  }
  out.push_back(n - 1);
  return out;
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

}  // namespace

std::vector<fs::path> draw_plot(const Eigen::MatrixXd& log, const PlotStyle& style, const fs::path& out_dir,
                                const std::string& stem) {
  const fs::path gnuplot = require_program("gnuplot", "gnuplot-nox", "the plot '" + stem + "'");
  const int signals = static_cast<int>(log.cols()) - 1;
  TempDir tmp;
  fs::create_directories(out_dir);

  // Data: one block per signal (gnuplot's `index i`), thinned for drawing.
  std::vector<bool> has_points(std::max(signals, 0), false);
  {
    std::ofstream data(tmp.path() / "data.dat");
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
  }

  const bool overlay = style.layout.kind == Layout::Kind::Overlay || signals <= 1;
  int rows = 1, cols = 1;
  if (!overlay) {
    if (style.layout.kind == Layout::Kind::Grid) {
      rows = style.layout.rows;
      cols = style.layout.cols;
    } else {
      rows = signals;
    }
  }
  const int width = std::max(900, 460 * cols);
  const int height = overlay ? 500 : std::max(420, 210 * rows + 70);
  const double t0 = log.rows() > 0 ? log(0, 0) : 0.0;
  double t1 = log.rows() > 0 ? log(log.rows() - 1, 0) : 1.0;
  const bool one_time = !(t1 > t0);
  if (one_time) t1 = t0 + 1;

  auto label_of = [&](int s) { return s < static_cast<int>(style.labels.size()) ? style.labels[s] : std::string("y") + std::to_string(s + 1); };

  std::ostringstream body;
  body << "set xrange [" << number(one_time ? t0 - 0.5 : t0) << ":" << number(one_time ? t1 - 0.5 : t1) << "]\n";
  body << "set grid lc rgb '#d8d8d8'\nset border lc rgb '#404040'\nset key outside right top box lc rgb '#c0c0c0'\n";
  // The legend sits right of the plot, never over the data; a fixed margin keeps panels aligned.
  std::size_t longest = 4;
  for (const auto& l : style.labels) longest = std::max(longest, l.size());
  body << "set rmargin " << std::min<std::size_t>(40, longest + 9) << "\n";
  body << "set offsets 0, 0, graph 0.05, graph 0.05\n";
  if (style.log_scale) body << "set logscale y\nset format y '%.0e'\n";
  else body << "set format y '%g'\n";
  const std::string lines = one_time ? "linespoints pt 7 ps 0.8" : "lines";
  if (overlay) {
    std::string unit;
    bool same_unit = true;
    for (int s = 0; s < signals; ++s) {
      const std::string u = unit_of(label_of(s));
      if (s == 0) unit = u;
      else if (u != unit) same_unit = false;
    }
    body << "set title " << gnuplot_string(style.title) << " font ',13'\n";
    body << "set xlabel " << gnuplot_string(style.xlabel) << "\n";
    const std::string ylabel = signals == 1 ? axis_label(label_of(0), style.log_scale)
                               : (same_unit && !unit.empty()) ? (style.log_scale ? "|u| [" + unit + "]" : "[" + unit + "]")
                               : (style.log_scale ? "|u|" : "");
    body << "set ylabel " << gnuplot_string(ylabel) << "\n";
    std::vector<std::string> parts;
    for (int s = 0; s < signals; ++s)
      if (has_points[s])
        parts.push_back("'data.dat' index " + std::to_string(s) + " using 1:2 with " + lines + " lw 1.5 title " +
                        gnuplot_string(label_of(s)));
    if (parts.empty()) {
      body << "set yrange [1e-16:1]\nset label 1 'no nonzero finite values to draw' at graph 0.5, graph 0.5 center\n";
      body << "plot 1/0 notitle\n";
    } else {
      body << "plot ";
      for (std::size_t i = 0; i < parts.size(); ++i) body << (i ? ", \\\n     " : "") << parts[i];
      body << "\n";
    }
  } else {
    body << "set multiplot layout " << rows << "," << cols << " title " << gnuplot_string(style.title) << " font ',13'\n";
    body << "set tmargin 1.5\nset lmargin 12\n";
    for (int s = 0; s < signals; ++s) {
      const int row = s / cols;
      const bool bottom = row == rows - 1 || s + cols >= signals;
      body << "set xlabel " << gnuplot_string(bottom ? style.xlabel : "") << "\n";
      body << "set ylabel " << gnuplot_string(axis_label(label_of(s), style.log_scale)) << "\n";
      if (has_points[s]) {
        body << "unset label 1\nset autoscale y\n";
        body << "plot 'data.dat' index " << s << " using 1:2 with " << lines << " lw 1.5 lc " << (s % 8) + 1
             << " title " << gnuplot_string(label_of(s)) << "\n";
      } else {
        body << "set yrange [1e-16:1]\nset label 1 'all zero (or not finite): nothing to draw on a log axis' at graph 0.5, "
                "graph 0.5 center\n";
        body << "plot 1/0 title " << gnuplot_string(label_of(s)) << "\n";
      }
    }
    body << "unset multiplot\n";
  }

  const fs::path png = out_dir / (stem + ".png");
  const fs::path svg = out_dir / (stem + ".svg");
  {
    std::ofstream script(tmp.path() / "plot.gp");
    script << "# drawn by blockrun for " << stem << "\nset encoding utf8\n";
    script << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'DejaVu Sans,10'\n";
    script << "set output " << gnuplot_string(fs::absolute(png).string()) << "\n" << body.str() << "unset output\n";
    script << "reset\nset terminal svg noenhanced size " << width << "," << height
           << " dynamic font 'DejaVu Sans,10' background '#ffffff'\n";
    script << "set output " << gnuplot_string(fs::absolute(svg).string()) << "\n" << body.str() << "unset output\n";
  }
  run_program(gnuplot, {"plot.gp"}, tmp.path(), "the plot '" + stem + "'");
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

}  // namespace visual

std::vector<fs::path> plot_logs(const LogBook& logs, const fs::path& out_dir) {
  std::vector<fs::path> written;
  std::vector<const Log*> todo;
  for (const auto& name : logs.names()) {
    const Log& log = logs.get(name);
    if (!visual::was_drawn(&log)) todo.push_back(&log);
  }
  if (todo.empty()) return written;
  visual::require_program("gnuplot", "gnuplot-nox", "--plot");
  for (const Log* log : todo) {
    visual::PlotStyle style;
    style.title = log->name();
    style.labels = log->labels();
    const Eigen::MatrixXd m = log->matrix();
    const auto files = visual::draw_plot(m, style, out_dir, log->name());
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

// ---------------------------------------------------------------------------------------------
// Diagrams through Graphviz

namespace {

struct Ports {
  std::vector<std::string> in, out;
};

bool is_rule(const std::string& name) {
  return name.find("..") != std::string::npos || name.find('<') != std::string::npos || name.find(' ') != std::string::npos;
}

bool is_number(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string port_name_of(const BlockModel& b) {
  if (b.params->is_object() && b.params->contains("port") && (*b.params)["port"].is_string())
    return (*b.params)["port"].get<std::string>();
  return b.name;
}

// A record field's text: Graphviz record labels treat {}|<> and quotes specially.
std::string record_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("{}|<>\"\\").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string dot_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {  // backslashes stay: record labels and \n line breaks are made by the caller
    if (c == '"') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string family_colour(const std::string& family) {
  static const std::map<std::string, std::string> colours = {
      {"sources", "#e3f4e1"}, {"math", "#ffffff"},     {"discrete", "#fff4d6"},
      {"sinks", "#e1ecf8"},   {"robotics", "#fde3cf"}, {"structure", "#eeeeee"}};
  const auto it = colours.find(family);
  return it == colours.end() ? "#ffffff" : it->second;
}

// A long line broken at spaces into lines of about `width` characters, joined by Graphviz's \n.
std::string wrapped(const std::string& text, std::size_t width) {
  std::string out, line, word;
  std::stringstream words(text);
  while (words >> word) {
    for (char& c : word)
      if (c == '\\' || c == '"') c = ' ';
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += (out.empty() ? "" : "\\n") + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\\n") + line;
  return out;
}

class DiagramDrawer {
 public:
  DiagramDrawer(const Registry& registry, const Program* program) : registry_(registry), program_(program) {}

  std::string dot(const DiagramModel& model) {
    out_ << "digraph " << dot_quoted(model.name) << " {\n"
         << "  rankdir=LR; newrank=true; nodesep=0.25; ranksep=0.5; bgcolor=white;\n"
         << "  label=" << dot_quoted(model.name + (model.description.empty() ? "" : "\\n" + wrapped(model.description, 110)))
         << "; labelloc=t; fontname=\"DejaVu Sans\"; fontsize=14;\n"
         << "  node [shape=record, fontname=\"DejaVu Sans\", fontsize=10, style=filled, fillcolor=white];\n"
         << "  edge [fontname=\"DejaVu Sans\", fontsize=9, arrowsize=0.7, color=\"#404040\"];\n";
    collect(model, "");
    diagram(model, "", "  ");
    out_ << "}\n";
    return out_.str();
  }

 private:
  // Which ports each block has: the compiled block's own (when the diagram compiles), else the
  // type's fixed port names, plus every port the links name.
  void collect(const DiagramModel& model, const std::string& prefix) {
    for (const auto& b : model.blocks) {
      const std::string path = prefix + b.name;
      if (b.subsystem) {
        collect(*b.subsystem, path + "/");
        continue;
      }
      Ports& p = ports_[path];
      const ProgramBlock* compiled = program_ ? program_->find(path) : nullptr;
      if (compiled) {
        for (int i = 0; i < compiled->block->input_count(); ++i) p.in.push_back(compiled->block->input_port(i).name);
        for (int i = 0; i < compiled->block->output_count(); ++i) p.out.push_back(compiled->block->output_port(i).name);
      } else if (const BlockInfo* info = registry_.find(b.type)) {
        for (const auto& d : info->inputs)
          if (!is_rule(d.name)) p.in.push_back(d.name);
        for (const auto& d : info->outputs)
          if (!is_rule(d.name)) p.out.push_back(d.name);
      }
    }
    for (const auto& link : model.links) {
      add_ref(model, prefix, link.from, false);
      for (const auto& to : link.to) add_ref(model, prefix, to, true);
    }
  }

  // The port a reference names on a plain block ("" = the only one, "2" = the second).
  std::string resolve(const std::string& path, const std::string& port, bool input) {
    auto& list = input ? ports_[path].in : ports_[path].out;
    if (port.empty()) return list.empty() ? (input ? "in" : "out") : list.front();
    if (is_number(port)) {
      const std::size_t i = std::stoul(port);
      if (i >= 1 && i <= list.size()) return list[i - 1];
      return (input ? "in" : "out") + port;
    }
    return port;
  }

  void add_ref(const DiagramModel& model, const std::string& prefix, const PortRef& ref, bool input) {
    const BlockModel* b = model.find_block(ref.block);
    if (!b || b->subsystem) return;
    const std::string path = prefix + ref.block;
    const std::string name = resolve(path, ref.port, input);
    auto& list = input ? ports_[path].in : ports_[path].out;
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  }

  // An enabled subsystem (spec 4.8) is drawn with a node for its enable port inside its cluster.
  static bool enabled(const BlockModel& b) {
    const Json& params = *b.params;
    return params.is_object() && params.contains("enable") && params["enable"].is_boolean() &&
           params["enable"].get<bool>();
  }
  static std::string enable_node(const std::string& path) { return path + "/:enable"; }  // no block is named so

  // The node and record field a link end attaches to. A subsystem's port is its Inport or Outport
  // block inside the cluster.
  std::string endpoint(const DiagramModel& model, const std::string& prefix, const PortRef& ref, bool input) {
    const BlockModel* b = model.find_block(ref.block);
    const std::string path = prefix + ref.block;
    if (b && b->subsystem && input && ref.port == "enable" && enabled(*b)) return dot_quoted(enable_node(path)) + ":w";
    if (b && b->subsystem) {
      const StructureRole want = input ? StructureRole::Inport : StructureRole::Outport;
      std::vector<const BlockModel*> candidates;
      for (const auto& inner : b->subsystem->blocks) {
        const BlockInfo* info = registry_.find(inner.type);
        if (info && info->role == want) candidates.push_back(&inner);
      }
      const BlockModel* hit = nullptr;
      if (ref.port.empty() && !candidates.empty()) hit = candidates.front();
      else if (is_number(ref.port) && std::stoul(ref.port) >= 1 && std::stoul(ref.port) <= candidates.size())
        hit = candidates[std::stoul(ref.port) - 1];
      else
        for (const BlockModel* c : candidates)
          if (port_name_of(*c) == ref.port) hit = c;
      if (hit) return dot_quoted(path + "/" + hit->name) + (input ? ":w" : ":e");
      return dot_quoted(path);
    }
    const std::string name = resolve(path, ref.port, input);
    const auto& list = input ? ports_[path].in : ports_[path].out;
    const auto it = std::find(list.begin(), list.end(), name);
    if (it == list.end()) return dot_quoted(path);
    return dot_quoted(path) + ":" + (input ? "i" : "o") + std::to_string(it - list.begin()) + (input ? ":w" : ":e");
  }

  void diagram(const DiagramModel& model, const std::string& prefix, const std::string& indent) {
    for (const auto& b : model.blocks) {
      const std::string path = prefix + b.name;
      const BlockInfo* info = registry_.find(b.type);
      if (b.subsystem) {
        out_ << indent << "subgraph " << dot_quoted("cluster_" + path) << " {\n"
             << indent << "  label=" << dot_quoted(b.name + " (Subsystem)") << "; style=\"rounded,filled\"; fillcolor=\"#f6f6f6\"; "
             << "color=\"#909090\"; fontsize=11;\n";
        diagram(*b.subsystem, path + "/", indent + "  ");
        if (enabled(b))
          out_ << indent << "  " << dot_quoted(enable_node(path)) << " [label=" << dot_quoted("enable\\n(Enable port)")
               << ", fillcolor=\"#d9d9d9\", style=\"rounded,filled\"];\n";
        out_ << indent << "}\n";
        continue;
      }
      const StructureRole role = info ? info->role : StructureRole::None;
      const Ports& p = ports_[path];
      std::string label = "{";
      if (role != StructureRole::Inport && !p.in.empty()) {
        label += "{";
        for (std::size_t i = 0; i < p.in.size(); ++i) {
          label += i ? "|<i" : "<i";
          label += std::to_string(i);
          label += "> ";
          label += record_text(p.in[i]);
        }
        label += "}|";
      }
      std::string type = b.type;
      if (role == StructureRole::Inport || role == StructureRole::Outport) type += " '" + port_name_of(b) + "'";
      label += record_text(b.name) + "\\n" + record_text("(" + type + ")");
      if (role != StructureRole::Outport && !p.out.empty()) {
        label += "|{";
        for (std::size_t i = 0; i < p.out.size(); ++i) {
          label += i ? "|<o" : "<o";
          label += std::to_string(i);
          label += "> ";
          label += record_text(p.out[i]);
        }
        label += "}";
      }
      label += "}";
      const std::string colour = role == StructureRole::Inport || role == StructureRole::Outport
                                     ? "#d9d9d9"
                                     : family_colour(info ? info->family : "");
      out_ << indent << dot_quoted(path) << " [label=" << dot_quoted(label) << ", fillcolor=" << dot_quoted(colour);
      if (role == StructureRole::Inport || role == StructureRole::Outport) out_ << ", style=\"rounded,filled\"";
      out_ << "];\n";
    }
    for (const auto& link : model.links) {
      const std::string from = endpoint(model, prefix, link.from, false);
      for (const auto& to : link.to) out_ << indent << from << " -> " << endpoint(model, prefix, to, true) << ";\n";
    }
  }

  const Registry& registry_;
  const Program* program_;
  std::map<std::string, Ports> ports_;
  std::ostringstream out_;
};

}  // namespace

std::string diagram_dot(const DiagramModel& model, const Registry& registry, const Program* program) {
  DiagramDrawer drawer(registry, program);
  return drawer.dot(model);
}

fs::path draw_diagram(const DiagramModel& model, const Registry& registry, const fs::path& out_dir) {
  const fs::path dot = visual::require_program("dot", "graphviz", "--draw");
  // The compiled diagram knows every block's exact ports; a diagram that does not compile is
  // still drawn, with the ports its links name.
  std::optional<Program> program;
  try {
    if (model.simulation) program = compile(model, registry);
  } catch (const Error&) {
  }
  DiagramDrawer drawer(registry, program ? &*program : nullptr);
  const std::string text = drawer.dot(model);
  visual::TempDir tmp;
  {
    std::ofstream file(tmp.path() / "diagram.dot");
    file << text;
  }
  fs::create_directories(out_dir);
  const fs::path svg = fs::absolute(out_dir / (model.name + ".svg"));
  const fs::path png = fs::absolute(out_dir / (model.name + ".png"));
  visual::run_program(dot, {"-Tsvg", "-o", svg.string(), "diagram.dot"}, tmp.path(), "the diagram '" + model.name + "'");
  visual::run_program(dot, {"-Tpng", "-Gdpi=96", "-o", png.string(), "diagram.dot"}, tmp.path(),
                      "the diagram '" + model.name + "'");
  return out_dir / (model.name + ".svg");
}

}  // namespace blockrun
