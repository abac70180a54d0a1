// `blockrun sweep` and `blockrun merge` as a user runs them: results.csv the same bytes for any
// --jobs and for merged shards, a case rerun from its row giving the same log bytes, exit statuses
// and what the refusals say.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/analysis/sweep_results.hpp"
#include "tests/engine/analysis/sweep_support.hpp"

namespace blockrun {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

struct Ran {
  int status = -1;
  std::string out, err;
};

// Runs `blockrun <args>` in `dir`.
Ran blockrun_in(const fs::path& dir, const std::string& args) {
  const fs::path binary = fs::path(BLOCKRUN_BINARY_DIR) / "blockrun";
  const std::string command = "cd '" + dir.string() + "' && '" + binary.string() + "' " + args + " >stdout.txt 2>stderr.txt </dev/null";
  const int raw = std::system(command.c_str());
  Ran r;
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  r.out = sweep_test::read(dir / "stdout.txt");
  r.err = sweep_test::read(dir / "stderr.txt");
  return r;
}

class SweepCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("toy.json", sweep_test::kToyDiagram);
    dir.write("s.json", sweep_test::kNoisySweep);
  }
  TempDir dir;
};

TEST_F(SweepCommand, ResultsAreByteIdenticalForOneAndTwoJobsAndForMergedShards) {
  const Ran one = blockrun_in(dir.path(), "sweep s.json --out one --jobs 1");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("s: 6 cases, 0 failed"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("results.csv timings.csv shard.json"), std::string::npos) << one.out;
  ASSERT_EQ(blockrun_in(dir.path(), "sweep s.json --out two --jobs 2 --quiet").status, 0);
  ASSERT_EQ(blockrun_in(dir.path(), "sweep s.json --out s0 --shard 0/2 --quiet").status, 0);
  ASSERT_EQ(blockrun_in(dir.path(), "sweep s.json --out s1 --shard 1/2 --quiet").status, 0);
  const Ran merged = blockrun_in(dir.path(), "merge s1 s0 --out merged");
  ASSERT_EQ(merged.status, 0) << merged.err;
  const std::string expected = sweep_test::read(dir / "one/results.csv");
  EXPECT_EQ(sweep_test::lines(expected).size(), 7u);
  EXPECT_EQ(sweep_test::read(dir / "two/results.csv"), expected);
  EXPECT_EQ(sweep_test::read(dir / "merged/results.csv"), expected);
  EXPECT_EQ(sweep_test::lines(sweep_test::read(dir / "s0/results.csv")).size(), 4u);  // cases 0, 2, 4
  EXPECT_EQ(sweep_test::lines(sweep_test::read(dir / "two/timings.csv"))[0], "case,seconds,worker");
}

TEST_F(SweepCommand, ACaseRerunWithItsSeedAndParametersWritesTheSameLogBytes) {
  ASSERT_EQ(blockrun_in(dir.path(), "sweep s.json --out sweep --quiet").status, 0);
  const std::vector<std::string> rows = sweep_test::lines(sweep_test::read(dir / "sweep/results.csv"));
  for (std::size_t row = 1; row < rows.size(); ++row) {
    const std::vector<std::string> f = split_csv_line(rows[row]);  // case,seed,g,q0_1,q0_2,noise,...
    const std::string rerun = "rerun" + f[0];
    const Ran r = blockrun_in(dir.path(), "toy.json --quiet --out " + rerun + " --seed " + f[1] + " --set g=" + f[2] +
                                              " --set 'q0=[" + f[3] + "," + f[4] + "]' --set noise=" + f[5]);
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* log : {"log_r.csv", "log_q.csv", "log.csv"})
      EXPECT_EQ(sweep_test::read(dir / rerun / log), sweep_test::read(dir / "sweep" / ("case_" + f[0]) / log))
          << "case " << f[0] << ": " << log;
  }
}

TEST_F(SweepCommand, FailedCasesAreListedWithTheirMessagesAndTheExitStatusIsOne) {
  dir.write("bad_case.json", R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"lo": [-10, 500, -1]},
    "metrics": {"b_min": {"log": "log", "reduce": "min", "columns": ["b"]}}})");
  const Ran r = blockrun_in(dir.path(), "sweep bad_case.json --out out");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("3 cases, 1 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("case 1 (lo=500) failed: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lower 500 is above upper 100"), std::string::npos) << r.out;
  const std::vector<std::string> rows = sweep_test::lines(sweep_test::read(dir / "out/results.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].substr(rows[1].size() - 4), ",ok,");
  EXPECT_NE(rows[2].find(",500,,failed,"), std::string::npos) << rows[2];
}

TEST_F(SweepCommand, ARefusedSweepExitsTwoBeforeAnyCaseRuns) {
  dir.write("bad.json", R"({"blockrun_sweep": 1, "diagram": "toy.json", "grid": {"K": [1, 2]},
    "metrics": {"m": {"log": "log", "reduce": "max"}}})");
  const Ran r = blockrun_in(dir.path(), "sweep bad.json --out out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.json:1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the diagram 'toy' has no parameter 'K'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(SweepCommand, MergeRefusesAMissingShardAndTheCommandLineIsChecked) {
  ASSERT_EQ(blockrun_in(dir.path(), "sweep s.json --out s0 --shard 0/2 --quiet").status, 0);
  const auto expect_refused = [&](const std::string& command, const std::string& words) {
    const Ran r = blockrun_in(dir.path(), command);
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find(words), std::string::npos) << command << ": " << r.err;
  };
  expect_refused("merge s0 --out merged", "3 of the sweep's 6 cases are in none of the folders: 1, 3, 5");
  expect_refused("sweep s.json --jobs 0", "--jobs: '0' is not a number of threads");
  expect_refused("sweep s.json --shard 2/2", "--shard: '2/2' is not I/M with 0 <= I < M");
  expect_refused("sweep s.json --set g=1", "are for one run, not a sweep");
}

}  // namespace
}  // namespace blockrun
