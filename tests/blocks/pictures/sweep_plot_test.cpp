// The sweep's pictures (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram, `blockrun sweep ... --plot`): a hand-made results.csv read back
// into the numbers handed to gnuplot, then drawn to valid PNG and SVG files.
#include "blocks/pictures/sweep_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/error.hpp"
#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using blockrun::Error;
using namespace blockrun::pictures;

namespace {

// Grid K (3 values) x 4 random cases (q0, a 2-vector, drawn), two metrics; case 5 failed (its
// message holds a comma, quotes and a line break), case 9's e_max diverged to inf.
const char* const kResults =
    "case,seed,K,q0_1,q0_2,e_max,q4_last,status,message\n"
    "0,11,100,0.5,-1.2,0.01,1,ok,\n"
    "1,12,100,0.6,-1.1,0.02,1.1,ok,\n"
    "2,13,100,0.7,-1,0.03,1.2,ok,\n"
    "3,14,100,0.8,-0.9,0.04,1.3,ok,\n"
    "4,15,200,0.5,-1.2,0.0050000000000000001,2,ok,\n"
    "5,16,200,0.6,-1.1,nan,nan,failed,\"step 512: block 'q' (DiscreteIntegrator), \"\"q\"\" is not finite,\n"
    "second line\"\n"
    "6,17,200,0.7,-1,0.006,2.2,ok,\"a note, quoted\"\n"
    "7,18,200,0.8,-0.9,0.0070000000000000001,2.4,ok,\n"
    "8,19,400,0.5,-1.2,50,3,ok,\n"
    "9,20,400,0.6,-1.1,inf,3.1000000000000001,ok,\n"
    "10,21,400,0.7,-1,60,3.2,ok,\n"
    "11,22,400,0.8,-0.9,70,3.2999999999999998,ok,\n";

SweepPlotColumns columns() {
  SweepPlotColumns c;
  c.title = "scara_K";
  c.grid = {"K"};
  c.metrics = {"e_max", "q4_last"};
  c.random_cases = 4;
  return c;
}

const SweepFigure& figure(const std::vector<SweepFigure>& figures, const std::string& stem) {
  for (const auto& f : figures)
    if (f.stem == stem) return f;
  throw std::runtime_error("no figure " + stem);
}

void expect_values(const std::vector<double>& actual, const std::vector<double>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i) EXPECT_DOUBLE_EQ(actual[i], expected[i]) << what << " [" << i << "]";
}

// The bins of a histogram that hold cases.
std::vector<double> nonzero_bins(const SweepSeries& s) {
  std::vector<double> bins;
  for (std::size_t b = 0; b < s.y.size(); ++b)
    if (s.y[b] != 0) bins.push_back(static_cast<double>(b));
  return bins;
}

}  // namespace

TEST(SweepPlot, MetricAgainstAGridParameterHasEveryFiniteDrawAndTheMeans) {
  blockrun::test::TempDir dir;
  const auto figures = sweep_plot_series(dir.write("results.csv", kResults), columns());
  ASSERT_EQ(figures.size(), 4u);  // per metric: against K, and its histogram
  EXPECT_EQ(figures[0].stem, "sweep_e_max_vs_K");
  EXPECT_EQ(figures[1].stem, "sweep_e_max_histogram");
  EXPECT_EQ(figures[2].stem, "sweep_q4_last_vs_K");
  EXPECT_EQ(figures[3].stem, "sweep_q4_last_histogram");

  const SweepFigure& e = figure(figures, "sweep_e_max_vs_K");
  EXPECT_FALSE(e.histogram);
  EXPECT_EQ(e.parameter, "K");
  EXPECT_EQ(e.failed, 1);      // case 5
  EXPECT_EQ(e.non_finite, 1);  // case 9's inf
  EXPECT_TRUE(e.log_axis);     // 0.005 .. 70: more than 2 decades, positive
  EXPECT_NE(e.title.find("scara_K: e_max vs K"), std::string::npos) << e.title;
  EXPECT_EQ(e.notes, "1 failed case left out, 1 non-finite value left out");
  ASSERT_EQ(e.series.size(), 1u);
  EXPECT_EQ(e.series[0].label, "e_max");
  expect_values(e.series[0].x, {100, 100, 100, 100, 200, 200, 200, 400, 400, 400}, "e_max x");
  expect_values(e.series[0].y, {0.01, 0.02, 0.03, 0.04, 0.005, 0.006, 0.007, 50, 60, 70}, "e_max y");
  expect_values(e.series[0].mean_x, {100, 200, 400}, "e_max mean x");
  expect_values(e.series[0].mean_y, {0.025, 0.006, 60}, "e_max mean y");

  const SweepFigure& q = figure(figures, "sweep_q4_last_vs_K");
  EXPECT_EQ(q.non_finite, 0);
  EXPECT_FALSE(q.log_axis);
  EXPECT_EQ(q.notes, "1 failed case left out");
  expect_values(q.series[0].y, {1, 1.1, 1.2, 1.3, 2, 2.2, 2.4, 3, 3.1, 3.2, 3.3}, "q4_last y");
  expect_values(q.series[0].mean_y, {1.15, 2.2, 3.15}, "q4_last mean y");
}

TEST(SweepPlot, HistogramsPerGridPointShareTheirBins) {
  blockrun::test::TempDir dir;
  const auto figures = sweep_plot_series(dir.write("results.csv", kResults), columns());

  // The bins: equal from the least value to the greatest, as many as give each grid point at
  // least Rice's ceil(2 n^(1/3)) across its own spread: K=100's 1 .. 1.3 (n = 4, 4 bins of 0.075)
  // over 1 .. 3.3 asks for ceil(2.3 / 0.075) = 31.
  const SweepFigure& q = figure(figures, "sweep_q4_last_histogram");
  EXPECT_TRUE(q.histogram);
  EXPECT_FALSE(q.log_axis);
  ASSERT_EQ(q.edges.size(), 32u);
  EXPECT_DOUBLE_EQ(q.edges.front(), 1);
  EXPECT_DOUBLE_EQ(q.edges.back(), 3.3);
  EXPECT_DOUBLE_EQ(q.edges[1], 1 + 2.3 / 31);
  ASSERT_EQ(q.series.size(), 3u);
  EXPECT_EQ(q.series[0].label, "K=100");
  EXPECT_EQ(q.series[1].label, "K=200");
  EXPECT_EQ(q.series[2].label, "K=400");
  EXPECT_DOUBLE_EQ(q.series[0].x[0], 1 + 2.3 / 62);  // the bins' centres
  expect_values(nonzero_bins(q.series[0]), {0, 1, 2, 4}, "K=100");     // 1, 1.1, 1.2, 1.3
  expect_values(nonzero_bins(q.series[1]), {13, 16, 18}, "K=200");     // 2, 2.2, 2.4 (case 5 failed)
  expect_values(nonzero_bins(q.series[2]), {26, 28, 29, 30}, "K=400"); // 3 .. 3.3, the last in the last bin
  for (const auto& s : q.series)
    for (double c : s.y) EXPECT_TRUE(c == 0 || c == 1) << s.label;
  EXPECT_NE(q.title.find("over 4 random cases per grid point"), std::string::npos) << q.title;

  // e_max: log-spaced bins from 0.005 to 70 (K=200's and K=400's spreads, log10 1.4 over 3
  // bins, ask for 86 across log10(70/0.005) = 4.15); the inf left out and counted.
  const SweepFigure& e = figure(figures, "sweep_e_max_histogram");
  EXPECT_TRUE(e.log_axis);
  EXPECT_EQ(e.non_finite, 1);
  ASSERT_EQ(e.edges.size(), 87u);
  EXPECT_DOUBLE_EQ(e.edges.front(), 0.005);
  EXPECT_DOUBLE_EQ(e.edges.back(), 70);
  EXPECT_NEAR(e.edges[43], std::sqrt(0.005 * 70), 1e-12);
  EXPECT_NEAR(e.series[0].x[0], std::sqrt(e.edges[0] * e.edges[1]), 1e-15);  // geometric centres
  expect_values(nonzero_bins(e.series[0]), {6, 12, 16, 18}, "K=100");
  expect_values(nonzero_bins(e.series[1]), {0, 1, 3}, "K=200");
  expect_values(nonzero_bins(e.series[2]), {82, 84, 85}, "K=400");
}

TEST(SweepPlot, AHistogramOfWidelyDifferentGridPointsIsCappedAt100Bins) {
  blockrun::test::TempDir dir;
  std::string text = "case,seed,k0,d,status,message\n";
  for (int i = 0; i < 8; ++i) text += std::to_string(i) + ",0,0," + std::to_string(0.1 * i) + ",ok,\n";
  for (int i = 0; i < 8; ++i) text += std::to_string(8 + i) + ",0,1," + std::to_string(6 + 1e-6 * i) + ",ok,\n";
  SweepPlotColumns c;
  c.grid = {"k0"};
  c.metrics = {"d"};
  c.random_cases = 8;
  const SweepFigure& f = figure(sweep_plot_series(dir.write("results.csv", text), c), "sweep_d_histogram");
  EXPECT_EQ(f.edges.size(), 101u);
  ASSERT_EQ(f.series[1].y.size(), 100u);
  EXPECT_EQ(f.series[1].y[99], 8);  // k0=1's spread of 7e-6 in one bin: the cap, not 10^7 bins
}

TEST(SweepPlot, SeveralGridParametersGiveALinePerCombinationOfTheOthers) {
  blockrun::test::TempDir dir;
  const fs::path csv = dir.write("results.csv",
                                 "case,seed,K,k0,v_1,v_2,m,status,message\n"
                                 "0,0,100,0,1,2,10,ok,\n"
                                 "1,0,100,5,1,2,11,ok,\n"
                                 "2,0,200,0,1,2,20,ok,\n"
                                 "3,0,200,5,1,2,-nan,ok,\n");
  SweepPlotColumns c;
  c.grid = {"K", "k0", "v"};  // v, a vector, is no x axis but tells the lines apart
  c.metrics = {"m"};
  const auto figures = sweep_plot_series(csv, c);
  ASSERT_EQ(figures.size(), 2u);  // m against K and against k0; no histogram without random cases
  const SweepFigure& k = figure(figures, "sweep_m_vs_K");
  ASSERT_EQ(k.series.size(), 2u);
  EXPECT_EQ(k.series[0].label, "k0=0, v=(1, 2)");
  EXPECT_EQ(k.series[1].label, "k0=5, v=(1, 2)");
  expect_values(k.series[0].x, {100, 200}, "k0=0 x");
  expect_values(k.series[0].y, {10, 20}, "k0=0 y");
  expect_values(k.series[1].y, {11}, "k0=5 y");  // -nan (as the sweep writes it) left out
  EXPECT_TRUE(k.series[0].mean_x.empty());
  EXPECT_EQ(k.non_finite, 1);
  EXPECT_FALSE(k.log_axis);  // 10 .. 20 is one decade
  EXPECT_EQ(k.title, "m vs K");
  EXPECT_EQ(k.notes, "1 non-finite value left out");
  const SweepFigure& k0 = figure(figures, "sweep_m_vs_k0");
  EXPECT_EQ(k0.series[0].label, "K=100, v=(1, 2)");
  expect_values(k0.series[0].x, {0, 5}, "K=100 x");
}

TEST(SweepPlot, AResultsFileThatCannotBeReadIsRefusedWithItsLine) {
  blockrun::test::TempDir dir;
  auto refusal = [&](const std::string& text) {
    try {
      sweep_plot_series(dir.write("bad.csv", text), columns());
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return Error("accepted");
  };
  const std::string header = "case,seed,K,q0_1,q0_2,e_max,q4_last,status,message\n";
  {
    const Error e = refusal(header + "0,1,100,0.5,-1.2,0.01,1,ok,\"two\nlines\"\n1,2,100,0.5,-1.2,0.01,ok,\n");
    EXPECT_EQ(e.where().line, 4) << e.what();  // the second record starts on line 4
    EXPECT_NE(e.message().find("has 8 fields where the header has 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.csv:4"), std::string::npos) << e.what();
  }
  {
    const Error e = refusal(header + "0,1,100,0.5,-1.2,fast,1,ok,\n");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(e.message().find("column 'e_max' holds 'fast', not a number"), std::string::npos) << e.what();
  }
  {
    const Error e = refusal("case,seed,K,e_max,status,message\n");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(e.message().find("no column 'q4_last'"), std::string::npos) << e.what();
  }
  {
    const Error e = refusal("case,seed,Kp,e_max,q4_last,status,message\n");
    EXPECT_NE(e.message().find("no column 'K'"), std::string::npos) << e.what();
  }
  {
    const Error e = refusal(header + "0,1,100,0.5,-1.2,0.01,1,failed,\"never closed\n");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(e.message().find("never closed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(refusal("").where().line, 1);
  try {
    sweep_plot_series(dir / "missing.csv", columns());
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
  }
}

TEST(SweepPlot, DrawsEachPictureToPngAndSvg) {
  if (!blockrun::test::have_program("gnuplot")) GTEST_SKIP() << "gnuplot missing";
  blockrun::test::TempDir dir;
  const fs::path out = dir / "pictures";
  const auto files = plot_sweep(dir.write("results.csv", kResults), columns(), out);
  ASSERT_EQ(files.size(), 8u);
  for (const char* stem : {"sweep_e_max_vs_K", "sweep_e_max_histogram", "sweep_q4_last_vs_K", "sweep_q4_last_histogram"}) {
    const fs::path png = out / (std::string(stem) + ".png");
    const fs::path svg = out / (std::string(stem) + ".svg");
    EXPECT_NE(std::find(files.begin(), files.end(), png), files.end()) << stem;
    const std::string png_bytes = blockrun::test::read_text(png);
    ASSERT_GT(png_bytes.size(), 1000u) << stem;
    EXPECT_EQ(png_bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << stem;
    const std::string s = blockrun::test::read_text(svg);
    EXPECT_NE(s.find("<svg"), std::string::npos) << stem;
    EXPECT_NE(s.find("</svg>"), std::string::npos) << stem;
    EXPECT_NE(s.find("1 failed case left out"), std::string::npos) << stem;
    if (blockrun::test::have_program("convert")) {
      // ImageMagick decodes it: the size asked for, and more than a blank page's colours.
      FILE* pipe = popen(("convert '" + png.string() + "' -format '%w %h %k' info: 2>/dev/null").c_str(), "r");
      int w = 0, h = 0;
      long colours = 0;
      ASSERT_TRUE(pipe);
      EXPECT_EQ(std::fscanf(pipe, "%d %d %ld", &w, &h, &colours), 3) << stem;
      pclose(pipe);
      EXPECT_EQ(w, 900) << stem;
      EXPECT_EQ(h, 500) << stem;
      EXPECT_GT(colours, 8) << stem;
    }
  }
  EXPECT_NE(blockrun::test::read_text(out / "sweep_e_max_histogram.svg").find("K=200"), std::string::npos);
  EXPECT_NE(blockrun::test::read_text(out / "sweep_e_max_vs_K.svg").find("mean over the draws"), std::string::npos);
}

TEST(SweepPlot, ASweepWithNothingFiniteStillDrawsAndSaysSo) {
  if (!blockrun::test::have_program("gnuplot")) GTEST_SKIP() << "gnuplot missing";
  blockrun::test::TempDir dir;
  const fs::path csv = dir.write("results.csv",
                                 "case,seed,K,e_max,status,message\n"
                                 "0,1,100,inf,ok,\n"
                                 "1,2,100,-nan,ok,\n"
                                 "2,3,200,,failed,\"the run stopped, \"\"q\"\" not finite\"\n"
                                 "3,4,200,nan,ok,\n");
  SweepPlotColumns c;
  c.grid = {"K"};
  c.metrics = {"e_max"};
  c.random_cases = 2;
  const auto figures = sweep_plot_series(csv, c);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].notes, "1 failed case left out, 3 non-finite values left out");
  EXPECT_FALSE(figures[1].log_axis);
  const auto files = plot_sweep(csv, c, dir / "out");
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) EXPECT_GT(fs::file_size(f), 500u) << f;
  EXPECT_NE(blockrun::test::read_text(dir / "out" / "sweep_e_max_histogram.svg").find("no finite values to draw"),
            std::string::npos);
}
