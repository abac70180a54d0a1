// The sweep's pictures: results.csv read back (RFC 4180: quoted messages may hold commas, quotes
// and line breaks), turned into series of numbers (sweep_plot_series, which the tests check),
// then drawn by gnuplot through plot.cpp's render_gnuplot, so they look like the Scope plots.
#include "blocks/pictures/sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "engine/error.hpp"
#include "engine/io/csv.hpp"
#include "blocks/pictures/plot.hpp"
#include "blocks/pictures/external_programs.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

namespace {

// ---------------------------------------------------------------------------------------------
// Reading results.csv

// A number as the sweep writes it: 17 significant digits, inf, -inf or nan.
bool parse_number(const std::string& text, double& value) {
  const CsvNumber n = parse_csv_number(text, value);
  return n == CsvNumber::Ok || n == CsvNumber::NotFinite;
}

// One grid parameter's columns: one for a scalar, <name>_1.. for a vector.
struct ParameterColumns {
  std::string name;
  std::vector<std::size_t> columns;
  bool vector = false;
};

// The cases that ran (status ok), with what the pictures need of them.
struct Cases {
  std::vector<ParameterColumns> grid;
  std::vector<std::vector<std::vector<double>>> grid_values;  // [case][grid parameter][element]
  std::vector<std::vector<double>> metric_values;             // [case][metric]
  long failed = 0;
};

Cases read_cases(const fs::path& file, const SweepPlotColumns& columns) {
  std::optional<CsvReader> opened = CsvReader::open(file, Where::in_file(file.string()));
  if (!opened) throw Error("cannot read the sweep's results", Where::in_file(file.string()), "run the sweep first");
  CsvReader& reader = *opened;
  const auto error = [&](int line, const std::string& message, const std::string& hint = {}) {
    return Error(message, reader.where(line), hint);
  };
  const std::vector<CsvRecord> records = reader.records();
  if (records.empty())
    throw error(1, "the file is empty", "expected the header case,seed,<parameters>,<metrics>,status,message");
  const CsvRecord& header_record = records[0];
  const std::vector<std::string> header = header_record.texts();
  std::map<std::string, std::size_t> column_of;
  for (std::size_t j = 0; j < header.size(); ++j) column_of.emplace(header[j], j);
  const std::string header_text = join(header, ",");
  auto column = [&](const std::string& name, const std::string& what) {
    const auto it = column_of.find(name);
    if (it == column_of.end())
      throw error(header_record.line, "has no column '" + name + "' (" + what + ")", "its header is: " + header_text);
    return it->second;
  };
  const std::size_t status = column("status", "each case's status, ok or failed");

  Cases cases;
  for (const std::string& name : columns.grid) {
    ParameterColumns p{name, {}, false};
    if (const auto it = column_of.find(name); it != column_of.end()) {
      p.columns.push_back(it->second);
    } else {
      for (std::size_t k = 1;; ++k) {
        const auto element = column_of.find(name + "_" + std::to_string(k));
        if (element == column_of.end()) break;
        p.columns.push_back(element->second);
      }
      p.vector = true;
      if (p.columns.empty()) column(name, "a grid parameter, or " + name + "_1.. for a vector one");
    }
    cases.grid.push_back(std::move(p));
  }
  std::vector<std::size_t> metric_columns;
  for (const std::string& name : columns.metrics) metric_columns.push_back(column(name, "a metric"));

  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    if (record.fields.size() != header.size())
      throw error(record.line, "has " + std::to_string(record.fields.size()) + " fields where the header has " +
                                   std::to_string(header.size()),
                  "quote a field that holds a comma (RFC 4180)");
    if (record.fields[status].text != "ok") {
      ++cases.failed;
      continue;
    }
    auto number = [&](std::size_t j) {
      double v = 0;
      if (!parse_number(record.fields[j].text, v))
        throw error(record.line, "column '" + header[j] + "' holds '" + record.fields[j].text + "', not a number",
                           "a case with status ok has a number (or inf, -inf, nan) in every parameter and metric");
      return v;
    };
    std::vector<std::vector<double>> grid;
    for (const ParameterColumns& p : cases.grid) {
      std::vector<double> value;
      for (std::size_t j : p.columns) value.push_back(number(j));
      grid.push_back(std::move(value));
    }
    std::vector<double> metrics;
    for (std::size_t j : metric_columns) metrics.push_back(number(j));
    cases.grid_values.push_back(std::move(grid));
    cases.metric_values.push_back(std::move(metrics));
  }
  return cases;
}

// ---------------------------------------------------------------------------------------------
// The series

std::string value_text(const std::vector<double>& value) {
  if (value.size() == 1) return number_text(value[0]);
  std::vector<std::string> parts;
  for (double v : value) parts.push_back(number_text(v));
  std::string text = "(";
  text += join(parts);
  text += ')';
  return text;
}

// "K=100, k0=0" for the grid parameters `which` of a case.
std::string legend(const Cases& cases, std::size_t c, const std::vector<std::size_t>& which) {
  std::vector<std::string> parts;
  for (std::size_t p : which) parts.push_back(cases.grid[p].name + "=" + value_text(cases.grid_values[c][p]));
  return join(parts);
}

// Series by legend, in the order their first case comes.
class SeriesByLabel {
 public:
  SweepSeries& at(const std::string& label) {
    const auto [it, added] = index_.emplace(label, series_.size());
    if (added) series_.push_back(SweepSeries{label, {}, {}, {}, {}});
    return series_[it->second];
  }
  std::vector<SweepSeries> take() { return std::move(series_); }

 private:
  std::map<std::string, std::size_t> index_;
  std::vector<SweepSeries> series_;
};

// Positive and spanning more than 2 decades: drawn on a log axis.
bool spans_decades(const std::vector<double>& values) {
  if (values.empty()) return false;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *lo > 0 && *hi > *lo * 1e2;
}

std::string plural(long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "1 failed case left out, 2 non-finite values left out", or "".
std::string notes_of(long failed, long non_finite) {
  std::vector<std::string> notes;
  if (failed > 0) notes.push_back(plural(failed, "failed case", "failed cases") + " left out");
  if (non_finite > 0) notes.push_back(plural(non_finite, "non-finite value", "non-finite values") + " left out");
  return join(notes);
}

std::string title_of(const SweepPlotColumns& columns, const std::string& what) {
  return columns.title.empty() ? what : columns.title + ": " + what;
}

// The metric `m` against the scalar grid parameter `p`: a series per combination of the others.
SweepFigure metric_against(const Cases& cases, const SweepPlotColumns& columns, std::size_t m, std::size_t p) {
  SweepFigure f;
  f.metric = columns.metrics[m];
  f.parameter = cases.grid[p].name;
  f.stem = "sweep_" + f.metric + "_vs_" + f.parameter;
  f.failed = cases.failed;
  std::vector<std::size_t> others;
  for (std::size_t q = 0; q < cases.grid.size(); ++q)
    if (q != p) others.push_back(q);
  SeriesByLabel by_label;
  for (std::size_t c = 0; c < cases.metric_values.size(); ++c) {
    const double x = cases.grid_values[c][p][0];
    const double y = cases.metric_values[c][m];
    SweepSeries& s = by_label.at(others.empty() ? f.metric : legend(cases, c, others));
    if (!std::isfinite(x) || !std::isfinite(y)) {
      ++f.non_finite;
      continue;
    }
    s.x.push_back(x);
    s.y.push_back(y);
  }
  f.series = by_label.take();
  for (SweepSeries& s : f.series) {
    std::vector<std::size_t> order(s.x.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
    std::vector<double> x, y;
    for (std::size_t i : order) {
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
    }
    s.x = std::move(x);
    s.y = std::move(y);
    if (columns.random_cases <= 1) continue;
    for (std::size_t i = 0; i < s.x.size();) {
      std::size_t j = i;
      double sum = 0;
      for (; j < s.x.size() && s.x[j] == s.x[i]; ++j) sum += s.y[j];
      s.mean_x.push_back(s.x[i]);
      s.mean_y.push_back(sum / static_cast<double>(j - i));
      i = j;
    }
  }
  std::vector<double> values;
  for (const SweepSeries& s : f.series) values.insert(values.end(), s.y.begin(), s.y.end());
  f.log_axis = spans_decades(values);
  f.title = title_of(columns, f.metric + " vs " + f.parameter);
  f.notes = notes_of(f.failed, f.non_finite);
  return f;
}

// Rice's rule: about 2 n^(1/3) bins for n values.
int rice_bins(std::size_t n) { return static_cast<int>(std::ceil(2 * std::cbrt(static_cast<double>(n)))); }

// The bins shared by a figure's histograms (`groups`: each grid point's finite values), equal on
// the metric's axis (log-spaced on a log axis) from the least value to the greatest: as many as
// give each group at least Rice's count across its own spread, so that grid points whose values
// lie far apart (the point of a sweep) keep their shapes; at least 3, at most 100.
std::vector<double> bin_edges(const std::vector<std::vector<double>>& groups, bool log_axis) {
  auto scale = [&](double v) { return log_axis ? std::log10(v) : v; };
  double lo = INFINITY, hi = -INFINITY;
  int bins = 3;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    const auto [min, max] = std::minmax_element(g.begin(), g.end());
    lo = std::min(lo, *min);
    hi = std::max(hi, *max);
  }
  if (!(lo <= hi)) return {0.0, 1.0};  // nothing finite
  const double range = scale(hi) - scale(lo);
  for (const auto& g : groups) {
    if (g.size() < 2) continue;
    const auto [min, max] = std::minmax_element(g.begin(), g.end());
    const double spread = scale(*max) - scale(*min);
    if (spread > 0) bins = std::max(bins, static_cast<int>(std::min(100.0, std::ceil(range / (spread / rice_bins(g.size()))))));
  }
  bins = std::min(bins, 100);
  double a = scale(lo), b = scale(hi);
  if (b == a) {  // one value: a bin around it
    const double pad = a == 0 ? 0.5 : std::abs(a) * 0.05;
    a -= pad;
    b += pad;
  }
  std::vector<double> edges;
  for (int i = 0; i <= bins; ++i) {
    const double e = a + (b - a) * i / bins;
    edges.push_back(log_axis ? std::pow(10.0, e) : e);
  }
  if (hi > lo) {  // exactly the extremes, whatever the rounding of the steps
    edges.front() = lo;
    edges.back() = hi;
  }
  return edges;
}

// The distribution of metric `m` over the random draws, a histogram per grid point.
SweepFigure histogram_of(const Cases& cases, const SweepPlotColumns& columns, std::size_t m) {
  SweepFigure f;
  f.metric = columns.metrics[m];
  f.stem = "sweep_" + f.metric + "_histogram";
  f.histogram = true;
  f.failed = cases.failed;
  std::vector<std::size_t> all(cases.grid.size());
  std::iota(all.begin(), all.end(), 0);
  SeriesByLabel by_label;
  std::vector<double> values;
  for (std::size_t c = 0; c < cases.metric_values.size(); ++c) {
    const double v = cases.metric_values[c][m];
    SweepSeries& s = by_label.at(all.empty() ? f.metric : legend(cases, c, all));
    if (!std::isfinite(v)) {
      ++f.non_finite;
      continue;
    }
    s.y.push_back(v);  // the values for now, the counts below
    values.push_back(v);
  }
  f.series = by_label.take();
  std::vector<std::vector<double>> groups;
  for (const SweepSeries& s : f.series) groups.push_back(s.y);
  f.log_axis = spans_decades(values);
  f.edges = bin_edges(groups, f.log_axis);
  const std::size_t bins = f.edges.size() - 1;
  for (SweepSeries& s : f.series) {
    std::vector<double> counts(bins, 0.0);
    for (double v : s.y) {
      const auto it = std::upper_bound(f.edges.begin(), f.edges.end(), v);
      const std::size_t bin = std::min<std::size_t>(bins - 1, it == f.edges.begin() ? 0 : it - f.edges.begin() - 1);
      counts[bin] += 1;
    }
    s.x.clear();
    for (std::size_t b = 0; b < bins; ++b)
      s.x.push_back(f.log_axis ? std::sqrt(f.edges[b] * f.edges[b + 1]) : (f.edges[b] + f.edges[b + 1]) / 2);
    s.y = std::move(counts);
  }
  const std::string per = cases.grid.empty() ? "" : " per grid point";
  f.title = title_of(columns, f.metric + " over " + plural(columns.random_cases, "random case", "random cases") + per);
  f.notes = notes_of(f.failed, f.non_finite);
  return f;
}

// ---------------------------------------------------------------------------------------------
// Drawing

void write_points(std::ostream& out, const std::string& comment, const std::vector<double>& x, const std::vector<double>& y) {
  out << "# " << comment << "\n";
  for (std::size_t i = 0; i < x.size(); ++i) out << number_text(x[i]) << ' ' << number_text(y[i]) << '\n';
  out << "\n\n";
}

// The data file: per series, its points then its means (index 2s, 2s+1); a histogram's outline
// (index s) goes from 0 up and along each bin and back to 0.
void write_sweep_data(const SweepFigure& f, const fs::path& file) {
  std::ofstream out(file);
  for (const SweepSeries& s : f.series) {
    if (!f.histogram) {
      write_points(out, s.label + ": every case", s.x, s.y);
      write_points(out, s.label + ": means", s.mean_x, s.mean_y);
      continue;
    }
    std::vector<double> x{f.edges[0]}, y{0.0};
    for (std::size_t b = 0; b < s.y.size(); ++b) {
      x.insert(x.end(), {f.edges[b], f.edges[b + 1]});
      y.insert(y.end(), {s.y[b], s.y[b]});
    }
    x.push_back(f.edges.back());
    y.push_back(0.0);
    write_points(out, s.label, x, y);
  }
}

// A whole, round step between a histogram's count tics: 1, 2, 5, 10, 20, 50, ... for about 8 tics.
long count_step(double most) {
  long step = 1;
  for (long decade = 1; step * 8 < most; decade *= 10)
    for (long m : {1, 2, 5})
      if (step * 8 < most) step = m * decade;
  return step;
}

std::string sweep_commands(const SweepFigure& f, const SweepPlotColumns& columns) {
  std::ostringstream out;
  out << plot_look();
  out << "set title " << gnuplot_string(f.title);
  if (!f.notes.empty()) out << ".\"\\n\"." << gnuplot_string(f.notes);  // a second line
  out << " font ',13'\n";
  const char* axis = f.histogram ? "x" : "y";
  if (f.log_axis) out << "set logscale " << axis << "\nset format " << axis << " '%.0e'\n";
  else out << "set format " << axis << " '%g'\n";
  std::vector<std::string> parts;
  std::size_t longest = 8;  // the longest legend, for the right margin
  auto titled = [&](const std::string& legend) {
    longest = std::max(longest, legend.size());
    return " title " + gnuplot_string(legend);
  };
  const bool random = columns.random_cases > 1;
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    const SweepSeries& series = f.series[s];
    const std::string colour = " lc " + std::to_string(s % 8 + 1);
    if (f.histogram) {
      if (std::all_of(series.y.begin(), series.y.end(), [](double c) { return c == 0; })) continue;
      const std::string data = "'data.dat' index " + std::to_string(s) + " using 1:2";
      parts.push_back(data + " with filledcurves y=0 fs transparent solid 0.2 noborder" + colour + " notitle");
      parts.push_back(data + " with lines lw 1.5" + colour + titled(series.label));
      continue;
    }
    if (series.x.empty()) continue;
    const std::string data = "'data.dat' index ";
    const bool alone = f.series.size() == 1;
    if (random) {
      parts.push_back(data + std::to_string(2 * s) + " using 1:2 with points pt 7 ps 0.5" + colour +
                      (alone ? titled("every case") : " notitle"));
      parts.push_back(data + std::to_string(2 * s + 1) + " using 1:2 with linespoints pt 5 ps 0.9 lw 2" + colour +
                      titled(alone ? "mean over the draws" : series.label + " (mean)"));
    } else {
      parts.push_back(data + std::to_string(2 * s) + " using 1:2 with linespoints pt 7 ps 0.8 lw 1.5" + colour +
                      titled(series.label));
    }
  }
  if (f.histogram) {
    double most = 1;
    for (const SweepSeries& series : f.series)
      for (double c : series.y) most = std::max(most, c);
    out << "set xlabel " << gnuplot_string(f.metric) << "\nset ylabel 'cases'\nset yrange [0:*]\n";
    out << "set ytics 0, " << count_step(most) << "\n";
    out << "set xrange [" << number_text(f.edges.front()) << ":" << number_text(f.edges.back()) << "]\n";
    out << "set offsets 0, 0, graph 0.05, 0\n";
  } else {
    out << "set xlabel " << gnuplot_string(f.parameter) << "\nset ylabel " << gnuplot_string(f.metric) << "\n";
    out << "set autoscale fix\nset offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\n";
  }
  // The legend sits right of the plot, never over the data (as the Scope plots' does).
  out << "set rmargin " << std::min<std::size_t>(44, longest + 12) << "\n";
  if (parts.empty()) {
    out << "set xrange [0:1]\nset yrange [" << (f.log_axis ? "1e-16:1" : "0:1") << "]\n";
    out << "set label 1 'no finite values to draw' at graph 0.5, graph 0.5 center\nplot 1/0 notitle\n";
    return out.str();
  }
  out << plot_command(parts);
  return out.str();
}

}  // namespace

std::vector<SweepFigure> sweep_plot_series(const fs::path& results_csv, const SweepPlotColumns& columns) {
  const Cases cases = read_cases(results_csv, columns);
  std::vector<SweepFigure> figures;
  for (std::size_t m = 0; m < columns.metrics.size(); ++m) {
    for (std::size_t p = 0; p < cases.grid.size(); ++p)
      if (!cases.grid[p].vector) figures.push_back(metric_against(cases, columns, m, p));
    if (columns.random_cases > 1) figures.push_back(histogram_of(cases, columns, m));
  }
  return figures;
}

std::vector<fs::path> plot_sweep(const fs::path& results_csv, const SweepPlotColumns& columns, const fs::path& out_dir) {
  const std::string what = "the sweep's pictures";
  const fs::path gnuplot = require_program("gnuplot", "gnuplot-nox", what);
  const std::vector<SweepFigure> figures = sweep_plot_series(results_csv, columns);
  fs::create_directories(out_dir);
  TempDir tmp;
  std::vector<fs::path> written;
  for (const SweepFigure& f : figures) {
    write_sweep_data(f, tmp.path() / "data.dat");
    const auto files =
        render_gnuplot(gnuplot, tmp.path(), sweep_commands(f, columns), 900, 500, out_dir, f.stem, "the picture '" + f.stem + "'");
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

}  // namespace blockrun::pictures
