// Nothing finished is lost (docs/sweeps.md#nothing-finished-is-lost) through the library: the
// journal's lines, a journal cut by a kill mid-write and resumed, the refusals of a resume after
// the sweep changed, and a stop request that hands out no further case.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "blocks/library.hpp"
#include "engine/analysis/sweep.hpp"
#include "engine/analysis/sweep_journal.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "tests/engine/analysis/sweep_support.hpp"

namespace blockrun {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const Registry& journal_registry() {
  static const Registry r = standard_registry();
  return r;
}

// A grid value with a line break, a comma and a backslash, and a case that fails (a saturation
// with lower above upper), so that every kind of row goes through the journal.
constexpr const char* kAwkwardSweep = R"({"blockrun_sweep": 1, "diagram": "toy.json",
  "grid": {"g": ["1", "2 +\n3", "4, 5", "6 + 0*\"\\\\\""], "lo": [-10, 1000]},
  "metrics": {"a_last": {"log": "log", "reduce": "final", "columns": ["a"]}, "b_max": {"log": "log", "reduce": "max"}}})";

// The whole sweep into `dir` with its journal, as `blockrun sweep` does it.
std::string run_all(const Sweep& sweep, const fs::path& dir) {
  write_sweep_shard_info(sweep, dir);
  SweepJournal journal = SweepJournal::start(sweep, dir);
  SweepOptions options;
  options.jobs = 2;
  options.journal = &journal;
  write_sweep_results(sweep, run_sweep(sweep, options), dir);
  return sweep_test::read(dir / "results.csv");
}

// The rest of the sweep after `dir`'s journal, as `blockrun sweep --resume` does it.
std::string resume(const Sweep& sweep, const fs::path& dir, long* read_back = nullptr, long* skipped = nullptr) {
  check_resume(sweep, dir, 0, 1);
  SweepJournal journal = SweepJournal::resume(sweep, dir);
  std::vector<CaseResult> results = journal.finished();
  if (read_back) *read_back = static_cast<long>(results.size());
  if (skipped) *skipped = journal.skipped_lines();
  std::vector<long> to_run;
  for (long i = 0; i < sweep.cases(); ++i)
    if (std::none_of(results.begin(), results.end(), [&](const CaseResult& r) { return r.index == i; })) to_run.push_back(i);
  SweepOptions options;
  options.jobs = 2;
  options.journal = &journal;
  options.cases = to_run;
  for (CaseResult& r : run_sweep(sweep, options)) results.push_back(std::move(r));
  std::sort(results.begin(), results.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  write_sweep_results(sweep, results, dir);
  return sweep_test::read(dir / "results.csv");
}

class SweepJournalTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { dir.write("toy.json", sweep_test::kToyDiagram); }
  TempDir dir;
};

TEST_P(SweepJournalTest, AJournalCutAfterKRowsAndATornLineResumesToTheUninterruptedResults) {
  const fs::path file = dir.write("s.json", GetParam());
  const Sweep sweep = Sweep::load(file.string(), journal_registry());
  const std::string whole = run_all(sweep, dir / "whole");
  const std::string journal = sweep_test::read(dir / "whole/journal.csv");
  ASSERT_EQ(sweep_test::lines(journal).size(), static_cast<std::size_t>(1 + sweep.cases())) << journal;
  for (long k = 0; k < sweep.cases(); ++k) {
    // The header and k whole lines, then part of the next, as a kill mid-write leaves it.
    std::size_t cut = 0;
    for (long line = 0; line <= k; ++line) cut = journal.find('\n', cut) + 1;
    const std::size_t next_end = journal.find('\n', cut);
    std::string torn = journal.substr(0, cut + (next_end - cut) / 2);
    if (k % 2) torn += std::string(4096, '\0');  // the journal's unused space, as a kill leaves it
    const fs::path at = dir / ("cut" + std::to_string(k));
    fs::create_directories(at);
    fs::copy_file(dir / "whole/shard.json", at / "shard.json");
    dir.write("cut" + std::to_string(k) + "/journal.csv", torn);
    long read_back = -1, skipped = -1;
    EXPECT_EQ(resume(sweep, at, &read_back, &skipped), whole) << "cut after " << k << " rows";
    EXPECT_EQ(read_back, k);
    EXPECT_EQ(skipped, 1);
    // The torn part is gone: every line of the journal is a case's, each case once.
    const std::vector<std::string> lines = sweep_test::lines(sweep_test::read(at / "journal.csv"));
    EXPECT_EQ(lines.size(), static_cast<std::size_t>(1 + sweep.cases()));
    long again = -1;
    EXPECT_EQ(resume(sweep, at, &again), whole);  // a finished sweep resumed runs nothing
    EXPECT_EQ(again, sweep.cases());
  }
}

INSTANTIATE_TEST_SUITE_P(Sweeps, SweepJournalTest, ::testing::Values(sweep_test::kNoisySweep, kAwkwardSweep));

TEST(SweepJournal, ALineIsTakenOnlyWhenItIsWholeAndItsCheckMatches) {
  TempDir dir;
  dir.write("toy.json", sweep_test::kToyDiagram);
  const Sweep sweep = Sweep::load(dir.write("s.json", kAwkwardSweep).string(), journal_registry());
  CaseResult r = sweep.run_case(2);  // g = "2 +\n3": a line break in the row
  r.worker = "1";
  const std::string line = journal_line(sweep, r);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
  EXPECT_NE(line.find(R"("2 +\n3")"), std::string::npos) << line;
  CaseResult back;
  ASSERT_TRUE(read_journal_line(sweep, line, back));
  EXPECT_EQ(sweep.row(back), sweep.row(r));
  EXPECT_EQ(back.worker, "1");
  EXPECT_FALSE(read_journal_line(sweep, line.substr(0, line.size() - 1), back));  // no line break: torn
  std::string altered = line;
  altered[altered.find("ok")] = 'O';
  EXPECT_FALSE(read_journal_line(sweep, altered, back));
  const std::string failed = journal_line(sweep, sweep.run_case(1));  // lo = 1000 above upper 100
  ASSERT_TRUE(read_journal_line(sweep, failed, back));
  EXPECT_FALSE(back.ok);
  EXPECT_NE(back.message.find("lower 1000 is above upper 100"), std::string::npos) << back.message;
}

// What --resume refuses: the message names the file that changed, or the shard.
TEST(SweepJournal, AResumeIsRefusedWhenTheSweepFileTheDiagramOrTheShardChanged) {
  TempDir dir;
  dir.write("toy.json", sweep_test::kToyDiagram);
  const fs::path file = dir.write("s.json", sweep_test::kNoisySweep);
  {
    const Sweep sweep = Sweep::load(file.string(), journal_registry());
    run_all(sweep, dir / "out");
  }
  const auto refusal = [&](long shard, long shards) -> std::string {
    const Sweep sweep = Sweep::load(file.string(), journal_registry());
    try {
      check_resume(sweep, dir / "out", shard, shards);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(refusal(0, 1), "(no error)");
  EXPECT_NE(refusal(1, 2).find("holds shard 0/1 of the sweep, not 1/2"), std::string::npos) << refusal(1, 2);
  dir.write("s.json", std::string(sweep_test::kNoisySweep) + "\n");  // one more byte
  const std::string sweep_changed = refusal(0, 1);
  EXPECT_NE(sweep_changed.find("cannot resume"), std::string::npos) << sweep_changed;
  EXPECT_NE(sweep_changed.find("s.json' changed"), std::string::npos) << sweep_changed;
  EXPECT_EQ(sweep_changed.find("toy.json"), std::string::npos) << sweep_changed;
  dir.write("s.json", sweep_test::kNoisySweep);
  EXPECT_EQ(refusal(0, 1), "(no error)");
  std::string diagram = sweep_test::kToyDiagram;
  diagram.replace(diagram.find("\"lo\": -10"), 9, "\"lo\": -11");
  dir.write("toy.json", diagram);
  const std::string diagram_changed = refusal(0, 1);
  EXPECT_NE(diagram_changed.find("toy.json' changed"), std::string::npos) << diagram_changed;
  EXPECT_EQ(diagram_changed.find("s.json'"), std::string::npos) << diagram_changed;
}

TEST(SweepJournal, AResumeWithoutAJournalIsRefusedWithAHint) {
  TempDir dir;
  dir.write("toy.json", sweep_test::kToyDiagram);
  const Sweep sweep = Sweep::load(dir.write("s.json", sweep_test::kNoisySweep).string(), journal_registry());
  try {
    check_resume(sweep, dir / "nowhere", 0, 1);
    FAIL() << "resumed a folder with nothing in it";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing to resume"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("without --resume"), std::string::npos) << e.what();
  }
}

// The files of the diagram's subsystems and its data are hashed too.
TEST(SweepJournal, TheSourcesAreTheSweepTheDiagramItsSubsystemsAndItsDataFiles) {
  TempDir dir;
  dir.write("samples.csv", "t,x\n0,1\n1,2\n");
  dir.write("inner.json", R"({"blockrun": 1, "name": "inner", "blocks": [
    {"name": "u", "type": "Inport"}, {"name": "k", "type": "Gain", "params": {"gain": 2}}, {"name": "y", "type": "Outport"}],
    "links": [{"from": "u", "to": "k"}, {"from": "k", "to": "y"}]})");
  dir.write("top.json", R"({"blockrun": 1, "name": "top", "simulation": {"dt": 0.5, "t_final": 1},
    "parameters": {"g": 1},
    "blocks": [{"name": "data", "type": "FromWorkspace", "params": {"file": "samples.csv"}},
               {"name": "sub", "type": "Subsystem", "params": {"diagram": "inner.json"}},
               {"name": "scaled", "type": "Gain", "params": {"gain": "$g"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "data", "to": "sub"}, {"from": "sub", "to": "scaled"}, {"from": "scaled", "to": "log"}]})");
  const Sweep sweep = Sweep::load(
      dir.write("s.json", R"({"blockrun_sweep": 1, "diagram": "top.json", "grid": {"g": [1, 2]},
        "metrics": {"x": {"log": "log", "reduce": "final"}}})").string(), journal_registry());
  std::vector<std::string> names;
  for (const auto& [file, hash] : sweep_sources(sweep)) {
    names.push_back(fs::path(file).filename().string());
    EXPECT_EQ(hash.rfind("fnv1a64:", 0), 0u) << hash;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"inner.json", "s.json", "samples.csv", "top.json"}));
}

// Once a stop is requested no case is handed out, and what finished before is journaled.
TEST(SweepJournal, AStopRequestHandsOutNoFurtherCaseAndKeepsTheFinishedOnes) {
  TempDir dir;
  dir.write("toy.json", sweep_test::kToyDiagram);
  const Sweep sweep = Sweep::load(dir.write("s.json", sweep_test::kNoisySweep).string(), journal_registry());
  SweepJournal journal = SweepJournal::start(sweep, dir / "out");
  StopRequest stop;
  SweepOptions options;
  options.jobs = 1;
  options.stop = &stop;
  options.journal = &journal;
  options.progress = [&](long done, long, long) {
    if (done == 2) stop.request(2);
  };
  const std::vector<CaseResult> results = run_sweep(sweep, options);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].index, 0);
  EXPECT_EQ(results[1].index, 1);
  const std::string text = sweep_test::read(dir / "out/journal.csv");  // while open: zero bytes after the lines
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

}  // namespace
}  // namespace blockrun
