// Nothing finished is lost (docs/sweeps.md#nothing-finished-is-lost) as a user meets it: a real
// `blockrun sweep` killed with SIGKILL midway keeps its finished cases in DIR/journal.csv and
// `--resume` completes results.csv, the same bytes as an uninterrupted sweep's; SIGINT and SIGTERM
// print the command that resumes and exit 130 and 143; --resume refuses a changed sweep.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/cli_support.hpp"
#include "tests/engine/analysis/sweep_support.hpp"

namespace blockrun {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::cli::kBinary;

// 1000 steps a case, 3000 cases: long enough to be stopped midway, a fraction of a second whole.
constexpr const char* kRamp = R"({"blockrun": 1, "name": "ramp", "simulation": {"dt": 0.001, "t_final": 1},
  "parameters": {"g": 1},
  "blocks": [{"name": "clock", "type": "Clock"}, {"name": "scaled", "type": "Gain", "params": {"gain": "$g"}},
             {"name": "log", "type": "ToWorkspace", "params": {"labels": ["y"]}}],
  "links": [{"from": "clock", "to": "scaled"}, {"from": "scaled", "to": "log"}]})";
constexpr const char* kRampSweep = R"({"blockrun_sweep": 1, "diagram": "ramp.json",
  "random": {"cases": 3000, "seed": 5, "params": {"g": {"uniform": [0, 2]}}},
  "metrics": {"y_last": {"log": "log", "reduce": "final"}, "y_rms": {"log": "log", "reduce": "rms"}}})";

// The exit status, or 128 + the signal that ended it.
int wait_for(pid_t pid, const fs::path& dir) {
  const test::cli::Outcome o = test::cli::finish_blockrun(pid, dir);
  return o.signal ? 128 + o.signal : o.status;
}

long journal_rows(const fs::path& journal) {
  const std::string text = sweep_test::read(journal);
  const long lines = static_cast<long>(std::count(text.begin(), text.end(), '\n'));
  return lines > 0 ? lines - 1 : 0;
}

// Waits (up to 20 s) until the journal holds at least `rows` rows.
void wait_for_rows(const fs::path& journal, long rows) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (journal_rows(journal) < rows && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::microseconds(500));
}

class SweepResume : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("ramp.json", kRamp);
    dir.write("s.json", kRampSweep);
    const test::cli::Outcome whole = test::cli::run_blockrun_in(dir.path(), "sweep s.json --out whole --jobs 2 --quiet", dir.path());
    ASSERT_EQ(whole.status, 0) << whole.err;
    expected = sweep_test::read(dir / "whole/results.csv");
    ASSERT_EQ(sweep_test::lines(expected).size(), 3001u);
  }
  // Starts the sweep into dir/out, waits for 20 rows in its journal, sends `signal` and returns
  // the exit status.
  int interrupt(int signal) {
    const pid_t child = test::cli::start_blockrun(dir.path(), {"sweep", "s.json", "--out", "out", "--jobs", "1"}, dir.path());
    wait_for_rows(dir / "out/journal.csv", 20);
    kill(child, signal);
    return wait_for(child, dir.path());
  }
  std::string resume() {
    const test::cli::Outcome resumed = test::cli::run_blockrun_in(dir.path(), "sweep s.json --out out --resume --jobs 2", dir.path());
    EXPECT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("blockrun: resuming s: "), std::string::npos) << resumed.err;
    return sweep_test::read(dir / "out/results.csv");
  }
  TempDir dir;
  std::string expected;
};

TEST_F(SweepResume, ASweepKilledWithSigkillResumesToTheUninterruptedResults) {
  EXPECT_EQ(interrupt(SIGKILL), 128 + SIGKILL);
  const long kept = journal_rows(dir / "out/journal.csv");
  EXPECT_GE(kept, 20);
  EXPECT_LT(kept, 3000) << "the sweep ended before it was killed: nothing was tested";
  EXPECT_FALSE(fs::exists(dir / "out/results.csv"));
  EXPECT_EQ(resume(), expected);
}

TEST_F(SweepResume, SigintKeepsTheFinishedCasesPrintsTheResumeCommandAndExits130) {
  EXPECT_EQ(interrupt(SIGINT), 130);
  const std::string err = sweep_test::read(dir / "stderr.txt");
  EXPECT_NE(err.find("blockrun: stopped: "), std::string::npos) << err;
  EXPECT_NE(err.find("to resume: blockrun sweep s.json --out out --resume --jobs 1\n"), std::string::npos) << err;
  EXPECT_LT(journal_rows(dir / "out/journal.csv"), 3000);
  EXPECT_FALSE(fs::exists(dir / "out/results.csv"));
  EXPECT_EQ(resume(), expected);
}

TEST_F(SweepResume, SigtermExits143AndResumes) {
  EXPECT_EQ(interrupt(SIGTERM), 143);
  EXPECT_NE(sweep_test::read(dir / "stderr.txt").find("to resume: "), std::string::npos);
  EXPECT_EQ(resume(), expected);
}

// A full disk, as a test can make one (a file-size limit): the journal cannot take its first
// MiB, so the sweep stops before any case with exit 1, naming the file and the system's reason,
// and writes no results.csv (before: exit 0 and an empty results.csv).
TEST_F(SweepResume, AFullDiskIsARunFailureNamingTheJournal) {
  const pid_t child = test::cli::start_blockrun(dir.path(), {"sweep", "s.json", "--out", "full"}, dir.path(), 64 * 1024);
  const test::cli::Outcome o = test::cli::finish_blockrun(child, dir.path());
  EXPECT_EQ(o.signal, 0);
  EXPECT_EQ(o.status, 1) << o.out << o.err;
  EXPECT_NE(o.err.find("full/journal.csv: cannot write the sweep's journal: File too large"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "full/results.csv"));
}

TEST_F(SweepResume, AResumeAfterTheDiagramChangedIsRefusedNamingIt) {
  std::string diagram = kRamp;
  diagram.replace(diagram.find("\"g\": 1"), 6, "\"g\": 3");
  dir.write("ramp.json", diagram);
  const test::cli::Outcome o = test::cli::run_blockrun_in(dir.path(), "sweep s.json --out whole --resume", dir.path());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("ramp.json' changed"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("without --resume"), std::string::npos) << o.err;
  const test::cli::Outcome none = test::cli::run_blockrun_in(dir.path(), "sweep s.json --out empty --resume", dir.path());
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("nothing to resume"), std::string::npos) << none.err;
  const test::cli::Outcome run = test::cli::run_blockrun_in(dir.path(), "--resume ramp.json", dir.path());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--resume is for blockrun sweep"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace blockrun
