// The pictures of a parameter sweep (`blockrun sweep ... --plot`, docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram): each metric against
// each grid parameter, and the metrics' distributions over the random cases, read back from the
// sweep's results.csv and drawn through the same gnuplot path as the Scope plots (plot.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace blockrun::pictures {

struct SweepPlotColumns {
  std::string title;                 // the sweep's name, for titles
  std::vector<std::string> grid;     // the grid parameters' names, in order (a vector parameter's columns are <name>_1..)
  std::vector<std::string> metrics;  // the metrics' names, in order
  long random_cases = 0;             // draws per grid point (0: no random section)
};

// Reads results.csv (the header above; rows with status != ok are left out and counted in the
// picture's title) and draws into out_dir, returning the files written (.png and .svg each):
//  - sweep_<metric>_vs_<param>: each metric against each scalar grid parameter; with several
//    grid parameters one line per combination of the others (legend "other=value"), with random
//    cases per grid point the points of every draw plus a line through their means;
//  - sweep_<metric>_histogram (only with random_cases > 1): the metric's distribution over the
//    random cases, one histogram per grid point when there is a grid (legend "param=value").
// A log axis when a metric spans more than 2 decades and is positive. Refuses nothing silently:
// a results.csv that cannot be read throws blockrun::Error with the file and line.
std::vector<std::filesystem::path> plot_sweep(const std::filesystem::path& results_csv,
                                              const SweepPlotColumns& columns,
                                              const std::filesystem::path& out_dir);

// One line (or histogram) of a sweep picture, as the numbers handed to gnuplot.
struct SweepSeries {
  std::string label;                   // its legend: "other=value, ..." / "param=value", or the metric's name
  std::vector<double> x, y;            // a metric against a parameter: every finite case, by x then case;
                                       // a histogram: the bins' centres and the counts
  std::vector<double> mean_x, mean_y;  // with random cases (a metric against a parameter): the mean of
                                       // each grid point's finite draws, by x; else empty
};

// One picture of a sweep: what plot_sweep draws to <stem>.png and <stem>.svg.
struct SweepFigure {
  std::string stem;    // sweep_<metric>_vs_<param> or sweep_<metric>_histogram
  std::string metric, parameter;  // parameter: "" for a histogram
  std::string title;   // the sweep's title and what is drawn
  std::string notes;   // what was left out ("1 failed case left out, ..."), under the title; or ""
  bool histogram = false;
  bool log_axis = false;       // the metric's axis (y; x of a histogram) is logarithmic
  std::vector<double> edges;   // a histogram's bin edges (one more than bins; log-spaced on a log axis)
  long failed = 0;             // cases with status != ok, left out
  long non_finite = 0;         // ok cases whose metric (or parameter) is inf or nan, left out
  std::vector<SweepSeries> series;
};

// The pictures plot_sweep draws, with their data: read from results_csv (throws blockrun::Error
// with the file and line when it cannot be read, or lacks a column that `columns` names).
std::vector<SweepFigure> sweep_plot_series(const std::filesystem::path& results_csv, const SweepPlotColumns& columns);

}  // namespace blockrun::pictures
