// Nothing lost (docs/diagram-format.md#6-running-blockrun): a run interrupted by SIGINT or SIGTERM
// stops after the step in progress, writes every log as a finished run does (complete CSV rows,
// a readable MAT-file), says "stopped at t = ..." and exits 130 or 143; a write that fails (a
// file-size limit standing in for a full disk, a read-only folder) stops the run with exit 1,
// naming the file and the system's reason, and the summary claims no row that is not on file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/io/matfile.hpp"
#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace blockrun::test::cli;
using Scratch = blockrun::test::TempDir;
using blockrun::test::read_text;

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "expected '" << (part) << "' in:\n" << (text)

// A clock and a sine wave, muxed into the sinks `sinks` (ToWorkspace blocks: a name and its
// format), run to t_final at dt = 1 ms.
std::string clock_and_sine(const std::string& name, int t_final, const std::vector<std::pair<std::string, std::string>>& sinks) {
  std::string blocks, links;
  for (const auto& [sink, format] : sinks) {
    blocks += R"(, {"name": ")" + sink + R"(", "type": "ToWorkspace", "params": {"format": ")" + format + R"("}})";
    links += R"(, {"from": "both", "to": ")" + sink + R"("})";
  }
  return R"({"blockrun": 1, "name": ")" + name + R"(", "simulation": {"dt": 0.001, "t_final": )" + std::to_string(t_final) +
         R"(}, "blocks": [{"name": "clk", "type": "Clock"}, {"name": "wave", "type": "Sine"},
         {"name": "both", "type": "Mux", "params": {"inputs": 2}})" + blocks +
         R"(], "links": [{"from": "clk", "to": "both.in1"}, {"from": "wave", "to": "both.in2"})" + links + "]}";
}

// Long enough (10^6 steps) that a signal sent once the CSV log's first 64 kB are on file lands
// midway; `mat` (format mat) is written only when the run ends.
const std::string kLong = clock_and_sine("long", 1000, {{"csv", "csv"}, {"mat", "mat"}});

void write_file(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// Waits (polling, at most 20 s) until `file` holds at least `bytes` bytes.
bool wait_for_bytes(const fs::path& file, std::uintmax_t bytes) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < give_up) {
    std::error_code ec;
    if (fs::file_size(file, ec) >= bytes && !ec) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

struct CsvLog {
  std::size_t columns = 0;
  std::vector<std::vector<double>> rows;
};

// Every row of a CSV log, checked complete: as many fields as the header, each a whole number text.
CsvLog read_complete_rows(const fs::path& file) {
  CsvLog log;
  std::ifstream in(file);
  std::string line;
  EXPECT_TRUE(std::getline(in, line)) << file;
  log.columns = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  const std::string text = read_text(file);
  EXPECT_FALSE(text.empty());
  if (!text.empty()) EXPECT_EQ(text.back(), '\n') << "the last row is torn";
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    std::vector<double> row;
    const char* p = line.c_str();
    while (true) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p) {
        ADD_FAILURE() << file << ":" << number << ": not a number in '" << line << "'";
        return log;
      }
      if (*end == '\0') break;
      if (*end != ',') {
        ADD_FAILURE() << file << ":" << number << ": not a number in '" << line << "'";
        return log;
      }
      p = end + 1;
    }
    if (row.size() != log.columns) {
      ADD_FAILURE() << file << ":" << number << ": " << row.size() << " fields, the header has " << log.columns;
      return log;
    }
    log.rows.push_back(std::move(row));
  }
  return log;
}

// Times t_k = k * dt from 0 on, one row per step.
void expect_consecutive_times(const CsvLog& log, double dt) {
  for (std::size_t k = 0; k < log.rows.size(); ++k)
    if (std::abs(log.rows[k][0] - static_cast<double>(k) * dt) > 1e-9 * (1 + static_cast<double>(k) * dt)) {
      ADD_FAILURE() << "row " << k << " has t = " << log.rows[k][0];
      return;
    }
}

// The time in "blockrun: stopped at t = T".
double stopped_at(const std::string& err) {
  const std::string mark = "stopped at t = ";
  const auto at = err.find(mark);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(err.c_str() + at + mark.size(), nullptr);
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

void interrupt_midway(int signal, int expected_status, bool plot = false) {
  Scratch s;
  write_file(s.path() / "long.json", kLong);
  std::vector<std::string> args = {"long.json", "--out", "out"};
  if (plot) args.push_back("--plot");
  const pid_t pid = start_blockrun(s.path(), args, s.path());
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_bytes(s.path() / "out" / "csv.csv", 64 * 1024)) << "the run never wrote its log";
  kill(pid, signal);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.signal, 0) << "killed instead of stopping";
  ASSERT_EQ(o.status, expected_status) << o.out << o.err;

  const CsvLog csv = read_complete_rows(s.path() / "out" / "csv.csv");
  EXPECT_EQ(csv.columns, 3u);
  ASSERT_GT(csv.rows.size(), 1000u);
  EXPECT_LT(csv.rows.size(), 1000001u) << "the signal came after the run's end";
  expect_consecutive_times(csv, 0.001);
  EXPECT_EQ(stopped_at(o.err), csv.rows.back()[0]) << o.err;  // the last logged step's time
  EXPECT_HAS(o.out, "csv.csv  (" + std::to_string(csv.rows.size()) + " rows");

  // The MAT log, kept in memory during the run, is written with the same steps.
  const blockrun::matfile::Reader reader(s.path() / "out" / "mat.mat");
  const blockrun::matfile::Value mat = reader.read("mat");
  const blockrun::matfile::Value* time = mat.field("time");
  ASSERT_NE(time, nullptr);
  ASSERT_EQ(time->matrix.rows(), static_cast<Eigen::Index>(csv.rows.size()));
  EXPECT_EQ(time->matrix(time->matrix.rows() - 1, 0), csv.rows.back()[0]);
  const blockrun::matfile::Value* signals = mat.field("signals");
  ASSERT_NE(signals, nullptr);
  ASSERT_NE(signals->field("values"), nullptr);
  EXPECT_EQ(signals->field("values")->matrix.rows(), time->matrix.rows());
  EXPECT_EQ(signals->field("values")->matrix(5, 1), csv.rows[5][2]);
  EXPECT_HAS(o.out, "mat.mat  (" + std::to_string(csv.rows.size()) + " rows");
  if (plot) {  // --plot still draws, the logs up to the stop
    const std::string svg = read_text(s.path() / "out" / "csv.svg");
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_TRUE(fs::exists(s.path() / "out" / "mat.png"));
  }
}

TEST(Interrupted, SigintStopsAfterTheStepWritesCompleteLogsAndExits130) { interrupt_midway(SIGINT, 130); }

TEST(Interrupted, SigtermStopsAfterTheStepWritesCompleteLogsAndExits143) { interrupt_midway(SIGTERM, 143); }

// A shell starts a script's background job with SIGINT ignored, so that Ctrl-C stops only the
// foreground one: blockrun leaves it ignored, and SIGTERM still stops it.
TEST(Interrupted, AnIgnoredSigintStaysIgnored) {
  Scratch s;
  write_file(s.path() / "long.json", kLong);
  const pid_t pid = start_blockrun(s.path(), {"long.json", "--out", "out"}, s.path(), 0, /*sigint_ignored=*/true);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_bytes(s.path() / "out" / "csv.csv", 64 * 1024)) << "the run never wrote its log";
  kill(pid, SIGINT);
  const auto size_after_sigint = fs::file_size(s.path() / "out" / "csv.csv");
  EXPECT_TRUE(wait_for_bytes(s.path() / "out" / "csv.csv", size_after_sigint + 256 * 1024)) << "SIGINT stopped the run";
  kill(pid, SIGTERM);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.status, 143) << o.out << o.err;
}

TEST(Interrupted, PlotStillDrawsTheLogsUpToTheStop) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  interrupt_midway(SIGINT, 130, true);
}

// 10^5 rows of about 40 bytes: far beyond a 64 kB limit on the files blockrun may write.
const std::string kShort = clock_and_sine("short", 100, {{"big", "csv"}});

TEST(FailedWrite, AFileSizeLimitStopsTheRunNamingTheFileAndTheReasonAndClaimsOnlyTheRowsOnFile) {
  Scratch s;
  write_file(s.path() / "short.json", kShort);
  const pid_t pid = start_blockrun(s.path(), {"short.json", "--out", "out"}, s.path(), 64 * 1024);
  ASSERT_GT(pid, 0);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.signal, 0) << "killed by SIGXFSZ instead of failing";
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_HAS(o.err, "blockrun: run failed: out/big.csv: block 'big' (ToWorkspace): cannot write the log: File too large");
  // The file holds complete rows only, and the summary says how many.
  const CsvLog csv = read_complete_rows(s.path() / "out" / "big.csv");
  EXPECT_GT(csv.rows.size(), 100u);
  EXPECT_LT(csv.rows.size(), 100001u);
  expect_consecutive_times(csv, 0.001);
  EXPECT_HAS(o.out, "big.csv  (" + std::to_string(csv.rows.size()) + " rows, the rest not written: t, big_1, big_2)");
  EXPECT_EQ(o.out.find("100001 rows"), std::string::npos) << o.out;
}

TEST(FailedWrite, AMatFileCutShortByTheLimitIsARunFailureNamingIt) {
  Scratch s;
  write_file(s.path() / "short.json", kShort);
  const pid_t pid = start_blockrun(s.path(), {"short.json", "--out", "out", "--format", "mat"}, s.path(), 64 * 1024);
  ASSERT_GT(pid, 0);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.signal, 0);
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_HAS(o.err, "out/big.mat: block 'big' (ToWorkspace): cannot write the MAT-file");
  EXPECT_HAS(o.err, "File too large");
}

// gnuplot goes on, and exits 0, when its writes fail: a picture left without its end is a failure.
TEST(FailedWrite, APictureCutShortByTheLimitIsARunFailureNamingIt) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  Scratch s;
  write_file(s.path() / "s.json", R"({"blockrun": 1, "name": "s", "simulation": {"dt": 0.1, "t_final": 10},
    "blocks": [{"name": "wave", "type": "Sine"}, {"name": "scope", "type": "Scope"}],
    "links": [{"from": "wave", "to": "scope"}]})");
  const pid_t pid = start_blockrun(s.path(), {"s.json", "--out", "out"}, s.path(), 16 * 1024);
  ASSERT_GT(pid, 0);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_HAS(o.err, "out/scope.png: block 'scope' (Scope): cannot write the picture: File too large");
  EXPECT_HAS(o.out, "scope.csv  (101 rows: t, scope_1)");  // the log itself fits
  EXPECT_EQ(o.out.find("scope.png"), std::string::npos) << "the summary lists the picture it could not write:\n" << o.out;
}

// dot, like gnuplot, gives up on a write that fails ("gvwrite_no_z problem", exit 1), which read as
// a refusal: --draw now names the picture and the reason, a run failure.
TEST(FailedWrite, ADiagramsPictureCutShortByTheLimitIsARunFailureNamingIt) {
  if (std::system("command -v dot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no graphviz";
  Scratch s;
  const std::string diagram = (kSource / "diagrams/scara/jacobian_inverse.json").string();
  const pid_t pid = start_blockrun(s.path(), {"--draw", diagram, "--out", "out"}, s.path(), 20 * 1024);
  ASSERT_GT(pid, 0);
  const Outcome o = finish_blockrun(pid, s.path());
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_HAS(o.err, "out/scara_jacobian_inverse.png: cannot write the diagram's picture: File too large");
}

TEST(FailedWrite, AReadOnlyOutFolderIsARunFailureNamingTheFileAndPermissionDenied) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes into a read-only folder";
  Scratch s;
  write_file(s.path() / "short.json", kShort);
  fs::create_directories(s.path() / "out");
  chmod((s.path() / "out").c_str(), 0555);
  const Outcome o = run_blockrun_in(s.path(), "short.json --out out --t-final 1", s.path());
  chmod((s.path() / "out").c_str(), 0755);
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_HAS(o.err, "out/big.csv");
  EXPECT_HAS(o.err, "cannot write the log: Permission denied");
}

}  // namespace
