// Sweeps (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram) through the library: case numbering, draws, reductions worked by hand,
// results.csv's bytes whatever the threads, reruns from a row, failing cases and refusals.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <ostream>
#include <cstring>
#include <map>
#include <array>
#include <limits>
#include <random>

#include "blocks/library.hpp"
#include "engine/counter_random.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/log.hpp"
#include "engine/run/simulator.hpp"
#include "engine/analysis/sweep.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "tests/engine/analysis/sweep_support.hpp"

namespace blockrun {
namespace {

using test::TempDir;
using sweep_test::kToyDiagram;

const Registry& registry() {
  static const Registry r = standard_registry();
  return r;
}

std::string error_of(const std::string& path) {
  try {
    (void)Sweep::load(path, registry());
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sweep, CasesGoInGridOrderLastKeyFastestWithTheDrawsOfAPointTogether) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json",
    "grid": {"g": [1, 2], "lo": [-10, -20, -30]},
    "random": {"cases": 2, "params": {"q0": {"uniform": [[0, 10], [1, 11]]}}},
    "metrics": {"a_last": {"log": "log", "reduce": "final", "columns": ["a"]}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  ASSERT_EQ(sweep.cases(), 12);
  std::vector<std::pair<double, double>> grid;
  for (long i = 0; i < 12; ++i) {
    const SweepCase c = sweep.case_at(i);
    ASSERT_EQ(c.parameters.size(), 3u);
    EXPECT_EQ(c.parameters[0].first, "g");
    EXPECT_EQ(c.parameters[1].first, "lo");
    EXPECT_EQ(c.parameters[2].first, "q0");
    grid.emplace_back(c.parameters[0].second.get<double>(), c.parameters[1].second.get<double>());
  }
  const std::vector<std::pair<double, double>> expected = {{1, -10}, {1, -10}, {1, -20}, {1, -20}, {1, -30}, {1, -30},
                                                           {2, -10}, {2, -10}, {2, -20}, {2, -20}, {2, -30}, {2, -30}};
  EXPECT_EQ(grid, expected);
  EXPECT_EQ(sweep.parameter_columns(), (std::vector<std::string>{"g", "lo", "q0_1", "q0_2"}));
  EXPECT_EQ(sweep.header(), "case,seed,g,lo,q0_1,q0_2,a_last,status,message\n");
}

TEST(Sweep, ACaseDrawsAndSeedArePureFunctionsOfTheSweepSeedAndTheCaseNumber) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json",
    "random": {"cases": 2000, "seed": 7, "params": {"q0": {"uniform": [[0, 10], [1, 11]]}, "g": {"normal": [3, 0.5]}}},
    "metrics": {"a_last": {"log": "log", "reduce": "final", "columns": ["a"]}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  const Sweep again = Sweep::load(file.string(), registry());
  // The streams of docs/sweeps.md, written out.
  const std::uint64_t q0_key = counter_random::key(7, 0, "sweep parameter q0");
  const std::uint64_t g_key = counter_random::key(7, 0, "sweep parameter g");
  const std::uint64_t seed_key = counter_random::key(7, 0, "sweep run seed");
  double sum = 0, sum2 = 0;
  for (long i : {0L, 1L, 999L, 1999L}) {
    const SweepCase c = sweep.case_at(i);
    EXPECT_EQ(c.seed, counter_random::word(seed_key, i, 0));
    EXPECT_EQ(c.parameters[0].second[0].get<double>(), 0 + counter_random::unit(q0_key, i, 0));
    EXPECT_EQ(c.parameters[0].second[1].get<double>(), 10 + counter_random::unit(q0_key, i, 1));
    EXPECT_EQ(c.parameters[1].second.get<double>(), 3 + 0.5 * counter_random::normal(g_key, i, 0));
    EXPECT_EQ(again.case_at(i).parameters, c.parameters);
    EXPECT_EQ(again.case_at(i).seed, c.seed);
  }
  // The first case pinned: a change of the generator changes every sweep's cases.
  EXPECT_EQ(sweep.case_at(0).seed, 2744154914757253172ULL);
  EXPECT_EQ(sweep.case_at(0).parameters[0].second[0].get<double>(), 0.14367628818763534);
  for (long i = 0; i < sweep.cases(); ++i) {
    const SweepCase c = sweep.case_at(i);
    const double x = c.parameters[0].second[0].get<double>(), y = c.parameters[0].second[1].get<double>();
    ASSERT_TRUE(x >= 0 && x < 1 && y >= 10 && y < 11) << i;
    const double g = c.parameters[1].second.get<double>();
    sum += g;
    sum2 += g * g;
  }
  const double n = static_cast<double>(sweep.cases());
  EXPECT_NEAR(sum / n, 3.0, 4 * 0.5 / std::sqrt(n));  // four standard errors
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.5, 0.05);
}

// The toy diagram logs a = t and b = g*t (saturated below at lo) at t = 0, 0.25, ..., 1.
TEST(Sweep, EveryReductionMatchesItsHandWorkedValue) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"g": [-2]},
    "metrics": {
      "final": {"log": "log", "reduce": "final", "columns": ["b"]},
      "max": {"log": "log", "reduce": "max"}, "min": {"log": "log", "reduce": "min"},
      "mean": {"log": "log", "reduce": "mean"}, "max_abs": {"log": "log", "reduce": "max_abs"},
      "rms": {"log": "log", "reduce": "rms"}, "rms_a": {"log": "log", "reduce": "rms", "columns": ["a"]},
      "final_norm": {"log": "log", "reduce": "final_norm"}, "max_norm": {"log": "log", "reduce": "max_norm", "columns": ["b", "a"]},
      "rms_norm": {"log": "log", "reduce": "rms_norm"}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  const CaseResult r = sweep.run_case(0);
  ASSERT_TRUE(r.ok) << r.message;
  // a = 0, .25, .5, .75, 1 and b = -2a: sum a = 2.5, sum a^2 = 1.875, each row's norm sqrt(5) a.
  const std::vector<double> expected = {-2.0,
                                        1.0,
                                        -2.0,
                                        (2.5 - 5.0) / 10,
                                        2.0,
                                        std::sqrt((1.875 + 4 * 1.875) / 10),
                                        std::sqrt(1.875 / 5),
                                        std::sqrt(5.0),
                                        std::sqrt(5.0),
                                        std::sqrt(5 * 1.875 / 5)};
  ASSERT_EQ(r.metrics.size(), expected.size());
  for (std::size_t m = 0; m < expected.size(); ++m)
    EXPECT_NEAR(r.metrics[m], expected[m], 1e-15) << sweep.metrics()[m].name;
}

// max_norm and rms_norm of a long log (three chunks of the one pass and a part) are those of the
// row-by-row definition bit for bit: each row's 0 + a^2 + b^2 + c^2 in the columns' order, the
// largest's root, and the root of the mean of the squared roots summed in row order; with a NaN
// (either sign) or an inf in a row of the second chunk too. (The metrics name no columns: all of
// the log's, here three.)
TEST(Sweep, NormsOfALongLogAreTheRowByRowOnesBitForBit) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json",
    "metrics": {"max": {"log": "log", "reduce": "max_norm"}, "rms": {"log": "log", "reduce": "rms_norm"},
                "last": {"log": "log", "reduce": "final_norm"}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  const double inf = std::numeric_limits<double>::infinity();
  for (const double odd : {0.0, std::nan(""), -std::nan(""), inf}) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> value(-0.5, 0.5);
    LogBook logs;
    Log& log = logs.open("log", {"a", "b", "c"}, 1000, std::nullopt, true);
    std::vector<std::array<double, 3>> rows(1000);
    for (long k = 0; k < 1000; ++k) {
      for (double& v : rows[k]) v = value(random);
      if (k == 600) rows[k][1] = odd;
      // The largest row, whose square is 1 + 2 ulp in this order of the columns (1 + 1 ulp backwards).
      if (k == 700) rows[k] = {1, 0x1.8p-27, 0x1.8p-27};
      log.append(0.001 * static_cast<double>(k), rows[k].data());
    }
    double largest = -inf, sum = 0, last = 0;
    for (const auto& [a, b, c] : rows) {
      double s = 0;
      s += a * a;
      s += b * b;
      s += c * c;
      if (!std::isnan(largest)) largest = s > largest || std::isnan(s) ? s : largest;
      const double norm = std::sqrt(s);
      sum += norm * norm;
      last = norm;
    }
    const std::vector<double> expected = {std::sqrt(largest), std::sqrt(sum / 1000), last};
    const std::vector<double> got = sweep.reduce(logs);
    ASSERT_EQ(got.size(), 3u);
    for (std::size_t m = 0; m < 3; ++m)  // a NaN's sign is the compiler's choice of operand order
      EXPECT_TRUE(std::isnan(expected[m]) ? std::isnan(got[m]) : std::memcmp(&got[m], &expected[m], sizeof(double)) == 0)
          << sweep.metrics()[m].name << " with " << odd << ": " << got[m] << " against " << expected[m];
  }
}

TEST(Sweep, ResultsAreTheSameBytesWhateverTheThreadsAndShards) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", sweep_test::kNoisySweep);
  const Sweep sweep = Sweep::load(file.string(), registry());
  std::map<std::string, std::string> text;
  for (int jobs : {1, 2, 4}) {
    SweepOptions options;
    options.jobs = jobs;
    write_sweep_results(sweep, run_sweep(sweep, options), dir / ("jobs" + std::to_string(jobs)));
    text["jobs" + std::to_string(jobs)] = sweep_test::read(dir / ("jobs" + std::to_string(jobs)) / "results.csv");
  }
  for (long shard : {0L, 1L, 2L}) {
    SweepOptions options;
    options.shard = shard;
    options.shards = 3;
    write_sweep_results(sweep, run_sweep(sweep, options), dir / ("shard" + std::to_string(shard)), shard, 3);
  }
  merge_sweep_results({dir / "shard2", dir / "shard0", dir / "shard1"}, dir / "merged");
  text["merged"] = sweep_test::read(dir / "merged" / "results.csv");
  EXPECT_EQ(std::count(text["jobs1"].begin(), text["jobs1"].end(), '\n'), 1 + sweep.cases());
  for (const auto& [name, t] : text) EXPECT_EQ(t, text["jobs1"]) << name;
}

// The robotics blocks side by side: the robot model cache, the shared kinematic chains and the
// data-file cache (circle.csv, read by FromWorkspace and ArmAnimation) are used by every thread at
// once (CI runs this under ThreadSanitizer), and the figures do not depend on how many.
TEST(Sweep, TheScaraDiagramGivesTheSameFiguresOnOneThreadAndOnFour) {
  const std::string file = std::string(BLOCKRUN_SOURCE_DIR) + "/tests/engine/analysis/data/scara_K.json";
  const Sweep sweep = Sweep::load(file, registry());
  ASSERT_EQ(sweep.cases(), 12);
  SweepOptions one, four;
  one.jobs = 1;
  four.jobs = 4;
  const std::vector<CaseResult> a = run_sweep(sweep, one), b = run_sweep(sweep, four);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].ok && b[i].ok) << a[i].message << b[i].message;
    EXPECT_EQ(a[i].metrics, b[i].metrics) << "case " << i;
    EXPECT_EQ(sweep.row(a[i]), sweep.row(b[i]));
  }
  // K = 100, 250, 400 from starts near the path's: a tracking error that falls as K grows.
  EXPECT_GT(a[0].metrics[1], a[4].metrics[1]);
  EXPECT_GT(a[4].metrics[1], a[8].metrics[1]);
}

TEST(Sweep, RerunningACaseFromItsRowGivesItsMetricsBitForBit) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", sweep_test::kNoisySweep);
  const Sweep sweep = Sweep::load(file.string(), registry());
  write_sweep_results(sweep, run_sweep(sweep), dir / "out");
  const std::vector<std::string> lines = sweep_test::lines(sweep_test::read(dir / "out" / "results.csv"));
  const std::vector<std::string> header = split_csv_line(lines[0]);
  ASSERT_EQ(header, (std::vector<std::string>{"case", "seed", "g", "q0_1", "q0_2", "noise", "r_rms", "q_final", "status", "message"}));
  const auto diagram = load_diagram((dir / "toy.json").string(), registry());
  for (std::size_t row = 1; row < lines.size(); ++row) {
    const std::vector<std::string> f = split_csv_line(lines[row]);
    // What `blockrun toy.json --seed <seed> --set g=<g> --set q0=[<q0_1>,<q0_2>] --set noise=<noise>` compiles.
    CompileOptions options;
    options.seed = std::stoull(f[1]);
    options.overrides = {{"g", Json::parse(f[2])}, {"q0", Json::parse("[" + f[3] + "," + f[4] + "]")}, {"noise", Json::parse(f[5])}};
    Simulator simulator(compile(*diagram, registry(), options));
    ASSERT_TRUE(simulator.run().completed);
    const std::vector<double> metrics = sweep.reduce(simulator.logs());
    for (std::size_t m = 0; m < 2; ++m) {
      const double written = std::strtod(f[6 + m].c_str(), nullptr);
      EXPECT_EQ(std::memcmp(&written, &metrics[m], sizeof(double)), 0) << "row " << row << ": " << f[6 + m];
    }
  }
  // The random source draws differently in every case: the seeds are not all one.
  EXPECT_NE(split_csv_line(lines[1])[6], split_csv_line(lines[2])[6]);
}

TEST(Sweep, AFailingCaseIsARowWithItsMessageAndTheOthersStillRun) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"lo": [-10, 500, -1]},
    "metrics": {"b_min": {"log": "log", "reduce": "min", "columns": ["b"]}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  const std::vector<CaseResult> results = run_sweep(sweep);
  ASSERT_EQ(results.size(), 3u);
  EXPECT_TRUE(results[0].ok);
  EXPECT_FALSE(results[1].ok);
  EXPECT_TRUE(results[2].ok);
  EXPECT_NE(results[1].message.find("lower 500 is above upper 100"), std::string::npos) << results[1].message;
  EXPECT_EQ(results[0].metrics[0], -2.0);  // b = -2t down to -2
  EXPECT_EQ(results[2].metrics[0], -1.0);  // saturated at lo = -1
  const std::string row = sweep.row(results[1]);
  EXPECT_EQ(row.rfind("1,", 0), 0u);
  EXPECT_NE(row.find(",500,,failed,"), std::string::npos) << row;
  EXPECT_EQ(std::count(row.begin(), row.end(), '\n'), 1) << row;
}

TEST(Sweep, AThreadCompilesOnceAndReSetsEachCaseGivingWhatCompilingEachCaseGives) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"lo": [-10, 500, -1], "g": [-2, 3]},
    "random": {"cases": 2, "params": {"noise": {"uniform": [0, 1]}}},
    "metrics": {"b_min": {"log": "log", "reduce": "min", "columns": ["b"]}, "r_max": {"log": "log_r", "reduce": "max_norm"}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  SweepWorker worker;
  LogBook logs;
  for (long i = 0; i < sweep.cases(); ++i) {
    const CaseResult re_set = sweep.run_case(i, {}, worker), compiled = sweep.run_case(i, {}, logs);
    EXPECT_EQ(re_set.ok, compiled.ok) << "case " << i;
    EXPECT_EQ(re_set.message, compiled.message) << "case " << i;
    ASSERT_EQ(re_set.metrics.size(), compiled.metrics.size());
    for (std::size_t m = 0; m < re_set.metrics.size(); ++m)
      EXPECT_EQ(std::memcmp(&re_set.metrics[m], &compiled.metrics[m], sizeof(double)), 0) << "case " << i << ", metric " << m;
  }
  EXPECT_FALSE(sweep.run_case(4, {}, worker).ok);  // lo = 500: refused, as compiling refuses it
  EXPECT_EQ(worker.compiles(), 1);  // a refused case fails to compile and leaves the thread's diagram as it was
}

struct Refusal {
  const char* sweep;
  const char* wanted;
};

// In test names: the expected message's first words, as an identifier.
void PrintTo(const Refusal& r, std::ostream* os) {
  std::string name;
  for (const char* c = r.wanted; *c && name.size() < 48; ++c) name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  *os << name;
}

class SweepRefusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(SweepRefusal, IsRefusedBeforeAnyCaseRunsSayingWhatAndWhere) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", GetParam().sweep);
  const std::string message = error_of(file.string());
  EXPECT_NE(message.find(GetParam().wanted), std::string::npos) << message;
  EXPECT_NE(message.find("s.json:"), std::string::npos) << message;  // the sweep file, with a line
}

#define METRIC R"("metrics": {"m": {"log": "log", "reduce": "max"}})"
INSTANTIATE_TEST_SUITE_P(
    Catalogue, SweepRefusal,
    ::testing::Values(
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "gird": {}, )" METRIC "}", "unknown key 'gird' in the sweep file (did you mean 'grid'?)"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"gg": [1]}, )" METRIC "}", "has no parameter 'gg' (did you mean 'g'?)"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"m": {"log": "logg", "reduce": "max"}}})", "names no sink's log: 'logg' (did you mean 'log'?)"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"m": {"log": "log", "reduce": "max", "columns": ["c"]}}})", "the log 'log' has no column 'c'"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"m": {"log": "log", "reduce": "maximum"}}})", "unknown reduction 'maximum'"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"m": {"log": "log", "reduce": "final"}}})", "'final' reduces one column, and 2 are chosen"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "random": {"params": {"g": {"gaussian": [0, 1]}}}, )" METRIC "}", "unknown distribution 'gaussian' (expected one of: uniform, normal)"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "random": {"params": {"g": {"uniform": [2, 1]}}}, )" METRIC "}", "uniform's low 2 is above its high 1"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "random": {"params": {"g": {"normal": [0, -1]}}}, )" METRIC "}", "normal's std -1 is negative"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "random": {"params": {"q0": {"uniform": [[0, 0], [1, 1, 1]]}}}, )" METRIC "}", "arrays of different sizes: 2 and 3"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"q0": [[0, 0], [1, 1, 1]]}, )" METRIC "}", "the values of 'q0' have different sizes: an array of 2 and an array of 3"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"g": [1]}, "random": {"params": {"g": {"normal": [0, 1]}}}, )" METRIC "}", "the parameter 'g' is swept twice"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "nothere.json", )" METRIC "}", "nothere.json' does not exist"},
        Refusal{R"({"blockrun_sweep": 2, "diagram": "toy.json", )" METRIC "}", "unsupported sweep format version 2"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "random": {"cases": 0, "params": {"g": {"normal": [0, 1]}}}, )" METRIC "}", "random.cases must be a whole number >= 1"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"m": {"log": "log", "reduce": "max", "column": ["a"]}}})", "unknown key 'column' in metric 'm' (did you mean 'columns'?)"},
        Refusal{R"({"blockrun_sweep": 1, "diagram": "toy.json", "metrics": {"../e max": {"log": "log", "reduce": "max"}}})", "metric name '../e max' may use only letters, digits and _ (it names a column of results.csv and --plot's pictures, DIR/sweep_<metric>_...; did you mean '___e_max'?)"}));
#undef METRIC

TEST(SweepMerge, RefusesAMissingOrADuplicatedCase) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", sweep_test::kNoisySweep);
  const Sweep sweep = Sweep::load(file.string(), registry());
  for (long shard : {0L, 1L}) {
    SweepOptions options;
    options.shard = shard;
    options.shards = 2;
    write_sweep_results(sweep, run_sweep(sweep, options), dir / (shard == 0 ? "s0" : "s1"), shard, 2);
  }
  const auto merge_error = [&](const std::vector<std::filesystem::path>& dirs) -> std::string {
    try {
      merge_sweep_results(dirs, dir / "m");
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(merge_error({dir / "s0"}).find("3 of the sweep's 6 cases are in none of the folders: 1, 3, 5"), std::string::npos)
      << merge_error({dir / "s0"});
  EXPECT_NE(merge_error({dir / "s0", dir / "s1", dir / "s0"}).find("case 0 is in both"), std::string::npos);
  EXPECT_NE(merge_error({dir / "nothing"}).find("has no shard.json"), std::string::npos);
  EXPECT_EQ(merge_sweep_results({dir / "s1", dir / "s0"}, dir / "m").cases, 6);
}

// A string grid value (an expression) may hold a line break: results.csv quotes it, and merge
// reads the shards record by record, not line by line (it refused "the row does not start with a
// case number" at the value's second line).
TEST(SweepMerge, AValueWithALineBreakMergesToTheOneMachineResults) {
  TempDir dir;
  dir.write("toy.json", kToyDiagram);
  const auto file = dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "toy.json",
    "grid": {"g": ["1", "2 +\n3", "4, 5"]},
    "metrics": {"a_last": {"log": "log", "reduce": "final", "columns": ["a"]}}})");
  const Sweep sweep = Sweep::load(file.string(), registry());
  write_sweep_results(sweep, run_sweep(sweep, SweepOptions{}), dir / "one");
  for (long shard : {0L, 1L}) {
    SweepOptions options;
    options.shard = shard;
    options.shards = 2;
    write_sweep_results(sweep, run_sweep(sweep, options), dir / ("s" + std::to_string(shard)), shard, 2);
  }
  const MergeSummary merged = merge_sweep_results({dir / "s0", dir / "s1"}, dir / "m");
  EXPECT_EQ(merged.cases, 3);
  const std::string one = sweep_test::read(dir / "one" / "results.csv");
  EXPECT_NE(one.find(",\"2 +\n3\","), std::string::npos) << one;
  EXPECT_NE(one.find(",\"4, 5\","), std::string::npos) << one;
  EXPECT_EQ(sweep_test::read(dir / "m" / "results.csv"), one);
}

TEST(SweepCsv, FieldsWithCommasQuotesAndLineBreaksRoundTrip) {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "", "x\ny"};
  std::string line;
  for (const auto& f : fields) {
    if (&f != &fields[0]) line += ',';
    line += csv_field(f);
  }
  EXPECT_EQ(line, "plain,\"a,b\",\"say \"\"hi\"\"\",,\"x\ny\"");
  EXPECT_EQ(split_csv_line(line), fields);
}

}  // namespace
}  // namespace blockrun

namespace blockrun {
namespace {

TEST(SweepLaunch, ByMpiIsSaidByAnyOfTheLaunchersVariables) {
  const char* const names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMIX_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"};
  std::map<std::string, std::string> saved;
  for (const char* name : names)
    if (const char* v = std::getenv(name)) saved[name] = v, unsetenv(name);
  EXPECT_FALSE(launched_by_mpi());
  for (const char* name : names) {
    setenv(name, "2", 1);
    EXPECT_TRUE(launched_by_mpi()) << name;
    unsetenv(name);
  }
  for (const auto& [name, value] : saved) setenv(name.c_str(), value.c_str(), 1);
}

}  // namespace
}  // namespace blockrun
