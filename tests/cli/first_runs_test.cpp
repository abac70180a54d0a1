// The real `blockrun` binary on what a new user tries in the first hour: a folder instead of a
// diagram, a run too long to count or too large to keep in memory, an option where a value
// belongs, --version, what --check says, and the notes and warnings a run prints on stderr. Each
// answer is a message that says what and where, never a crash or a standard library's text.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace blockrun::test::cli;

using Scratch = blockrun::test::TempDir;
using blockrun::test::read_text;

// `blockrun ARGS` in the folder `where`, after `limits` (shell ulimit commands, or "").
Outcome run_blockrun(const std::string& args, const fs::path& where, const Scratch& scratch, const std::string& limits = "") {
  return run_blockrun_in(where, args, scratch.path(), limits);
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "expected '" << (part) << "' in:\n" << (text)
#define EXPECT_LACKS(text, part) EXPECT_EQ((text).find(part), std::string::npos) << "did not expect '" << (part) << "' in:\n" << (text)

const char* const kGain = R"({
  "blockrun": 1,
  "name": "gain",
  "simulation": {"dt": 0.1, "t_final": 1},
  "parameters": {"K": 2},
  "blocks": [
    {"name": "c", "type": "Constant", "params": {"value": [1, 2]}},
    {"name": "g", "type": "Gain", "params": {"gain": "$K"}},
    {"name": "log", "type": "ToWorkspace"}
  ],
  "links": [{"from": "c", "to": "g"}, {"from": "g", "to": "log"}]
})";

}  // namespace

// 1. A step count that does not fit ------------------------------------------------------------

TEST(StepCount, ARunOfMoreStepsThanCanBeCountedIsRefusedNamingTFinalAndDt) {
  Scratch s;
  s.write("gain.json", kGain);
  for (const char* mode : {"", "--check "}) {
    SCOPED_TRACE(mode);
    const Outcome o = run_blockrun(std::string(mode) + "gain.json --t-final 1e20 --out out", s.path(), s);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("blockrun: error: gain.json:4:", 0), 0u) << o.err;
    EXPECT_HAS(o.err, "t_final = 1e+20");
    EXPECT_HAS(o.err, "dt = 0.1");
    EXPECT_HAS(o.err, "1e+21 steps");
    EXPECT_HAS(o.err, "a larger dt or a smaller t_final");
    EXPECT_EQ(o.out, "");  // not "-9223372036854775807 of -9223372036854775807 steps"
    EXPECT_FALSE(fs::exists(s / "out" / "log.csv"));
  }
}

TEST(StepCount, ADtTooSmallToCountIsRefused) {
  Scratch s;
  std::string text = kGain;
  text.replace(text.find("\"dt\": 0.1"), 9, "\"dt\": 1e-300");
  s.write("tiny_dt.json", text);
  const Outcome o = run_blockrun("tiny_dt.json --out out", s.path(), s);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_HAS(o.err, "tiny_dt.json:4:");
  EXPECT_HAS(o.err, "dt = 1e-300");
  EXPECT_HAS(o.err, "t_final = 1");
  EXPECT_HAS(o.err, "1e+300 steps");
  EXPECT_EQ(o.out, "");
}

// 2. A folder instead of a diagram ---------------------------------------------------------------

TEST(Folder, AFolderIsRefusedWithTheDiagramsInIt) {
  Scratch s;
  s.write("diagrams/b.json", kGain);
  s.write("diagrams/a.json", kGain);
  s.write("diagrams/notes.txt", "not a diagram");
  for (const char* args : {"diagrams", "--check diagrams", "--draw diagrams", "sweep diagrams"}) {
    SCOPED_TRACE(args);
    const Outcome o = run_blockrun(std::string(args) + " --out out", s.path(), s);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("blockrun: error: ", 0), 0u) << o.err;
    EXPECT_HAS(o.err, std::string("'diagrams' is a folder, not a ") + (args[0] == 's' ? "sweep" : "diagram") + " file");
    EXPECT_HAS(o.err, "a.json, b.json");
    EXPECT_HAS(o.err, args[0] == 's' ? "blockrun sweep diagrams/a.json" : "blockrun diagrams/a.json");
    EXPECT_LACKS(o.err, "notes.txt");
    EXPECT_LACKS(o.err, "bad_alloc");
  }
}

TEST(Folder, AFolderOfFoldersNamesItsSubfolders) {
  Scratch s;
  s.write("diagrams/control/pi.json", kGain);
  s.write("diagrams/robots/arm.json", kGain);
  const Outcome o = run_blockrun("diagrams", s.path(), s);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_HAS(o.err, "'diagrams' is a folder, not a diagram file");
  EXPECT_HAS(o.err, "no .json file");
  EXPECT_HAS(o.err, "control/, robots/");
}

// 3. A MAT log too large for memory ---------------------------------------------------------------

TEST(MatLog, TooLargeForMemoryIsRefusedBeforeTheRunWithRowsBytesAndWhatToDo) {
  if (kSanitized) GTEST_SKIP() << "ASan and TSan reserve terabytes of address space: no ulimit -v";
  Scratch s;
  s.write("gain.json", kGain);
  // 10^9 + 1 rows of t and two values: 24 GB, under an address space of 1 GB.
  const Outcome o = run_blockrun("gain.json --t-final 1e8 --format mat --quiet --out out", s.path(), s, "ulimit -v 1000000");
  EXPECT_EQ(o.signal, 0);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(o.err.rfind("blockrun: error: gain.json:", 0), 0u) << o.err;
  EXPECT_HAS(o.err, "block 'log' (ToWorkspace)");
  EXPECT_HAS(o.err, "1000000001 rows x 3 columns");
  EXPECT_HAS(o.err, "24000000024 bytes");
  EXPECT_HAS(o.err, "CSV");
  EXPECT_HAS(o.err, "decimation");
  EXPECT_LACKS(o.err, "std::");
  EXPECT_LACKS(o.err, "bad_alloc");
}

// 4. An option where a value belongs -------------------------------------------------------------

TEST(OptionValue, AValueThatIsAnOptionIsRefusedForEveryOptionThatTakesOne) {
  Scratch s;
  s.write("gain.json", kGain);
  for (const char* args : {"gain.json --out --quiet", "gain.json --set --quiet", "gain.json --t-final --quiet",
                           "gain.json --seed --quiet", "gain.json --format --quiet", "--describe --quiet",
                           "sweep gain.json --jobs --quiet", "sweep gain.json --shard --quiet", "merge a --out --quiet"}) {
    SCOPED_TRACE(args);
    const Outcome o = run_blockrun(args, s.path(), s);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("blockrun: error: command line: ", 0), 0u) << o.err;
    EXPECT_HAS(o.err, "needs a value, found the option '--quiet'");
    EXPECT_FALSE(fs::exists(s / "--quiet"));
  }
  const Outcome o = run_blockrun("gain.json --out --quiet", s.path(), s);
  EXPECT_HAS(o.err, "--out DIR");
}

TEST(OptionValue, ANegativeNumberIsStillAValue) {
  Scratch s;
  s.write("gain.json", kGain);
  // Refused by what it means (before t_start), not as an option.
  const Outcome o = run_blockrun("gain.json --t-final -1 --out out", s.path(), s);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_HAS(o.err, "t_final (-1) is before t_start (0)");
  const Outcome g = run_blockrun("gain.json --set 'K=-1' --t-final 0.5 --quiet --out out", s.path(), s);
  EXPECT_EQ(g.status, 0) << g.err;
}

// 5. A variable-step solver that cannot meet its tolerance ----------------------------------------

TEST(SolverFailure, NamesTheBlockWhoseStateDominatesTheError) {
  Scratch s;
  // x' = x^2 from 1 blows up at t = 1.
  s.write("blowup.json", R"j({"blockrun": 1, "name": "blowup", "simulation": {"dt": 0.1, "t_final": 2},
    "blocks": [{"name": "x", "type": "Integrator", "params": {"initial": 1}}, {"name": "sq", "type": "Product"},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "x", "to": ["sq.in1", "sq.in2", "log"]}, {"from": "sq", "to": "x"}]})j");
  const Outcome o = run_blockrun("blowup.json --quiet --out out", s.path(), s);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_EQ(o.err.rfind("blockrun: run failed: blowup.json:2:17: block 'x' (Integrator): the solver ode45 cannot meet its "
                        "tolerances", 0), 0u) << o.err;
  EXPECT_HAS(o.err, "the error is largest in state 1 of 'x' (Integrator)");
}

// 6. A signal that overflows to inf ---------------------------------------------------------------

// x_{k+1} = 10 x_k from 1 (a UnitDelay fed back through a Gain): 1e308 at t = 308, inf from t = 309.
const char* const kOverflow = R"({
  "blockrun": 1,
  "name": "overflow",
  "simulation": {"dt": 1, "t_final": 400},
  "blocks": [
    {"name": "x", "type": "UnitDelay", "params": {"initial": 1}},
    {"name": "ten", "type": "Gain", "params": {"gain": 10}},
    {"name": "one", "type": "Constant", "params": {"value": 1}},
    {"name": "mux", "type": "Mux", "params": {"inputs": 2}},
    {"name": "log_x", "type": "ToWorkspace", "params": {"labels": ["one", "x"]}},
    {"name": "fine", "type": "ToWorkspace"}
  ],
  "links": [{"from": "x", "to": ["ten", "mux.in2"]}, {"from": "ten", "to": "x"}, {"from": "one", "to": ["mux.in1", "fine"]},
            {"from": "mux", "to": "log_x"}]
})";

TEST(NonFinite, ALogThatTurnsInfiniteIsReportedOnceWithTheTimeAndColumn) {
  Scratch s;
  s.write("overflow.json", kOverflow);
  for (const char* format : {"csv", "mat"}) {
    SCOPED_TRACE(format);
    const Outcome o = run_blockrun(std::string("overflow.json --quiet --format ") + format + " --out out", s.path(), s);
    EXPECT_EQ(o.status, 0) << o.err;
    EXPECT_EQ(o.err, "blockrun: warning: log_x: non-finite values from t = 309 on (first in column x)\n");
  }
}

// 7. --version, and what --check says --------------------------------------------------------------

TEST(Version, PrintsTheProjectsVersion) {
  Scratch s;
  const Outcome o = run_blockrun("--version", s.path(), s);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.out, "blockrun 0.1.0\n");
  EXPECT_EQ(o.err, "");
  const Outcome help = run_blockrun("--help", s.path(), s);
  EXPECT_HAS(help.out, "--version");
}

// The `--set q0=...` example of --help, the README and docs/diagram-format.md: one example, and
// with the shipped SCARA diagram it runs (q0 = [0,0,0.5,0], the example before, has the elbow
// straight, q2 = 0, where the Jacobian is singular: the run failed at step 0).
std::string q0_example(const std::string& text, const std::string& where) {
  const std::size_t at = text.find("--set q0=");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '--set q0=' example in " << where;
    return "";
  }
  const std::size_t begin = at + std::string("--set ").size();
  return text.substr(begin, text.find_first_of(" )`\n", begin) - begin);
}

TEST(Help, ItsSetExampleIsTheDocsOneAndRunsTheShippedScaraDiagram) {
  Scratch s;
  const Outcome help = run_blockrun("--help", s.path(), s);
  const std::string example = q0_example(help.out, "--help");
  EXPECT_EQ(example, "q0=[1,-1,0.6,0]");
  EXPECT_EQ(q0_example(read_text(kSource / "README.md"), "README.md"), example);
  EXPECT_EQ(q0_example(read_text(kSource / "docs" / "diagram-format.md"), "docs/diagram-format.md"), example);
  const Outcome o = run_blockrun("diagrams/scara/jacobian_inverse.json --quiet --set " + quote(example) + " --out " +
                                     quote((s / "out").string()),
                                 kSource, s);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const std::string log = read_text(s / "out" / "log_q.csv");
  EXPECT_HAS(log, "\n0,1,-1,0.59999999999999998,0\n");  // q(0) = q0
  EXPECT_HAS(log, "\n5,");                              // ... and all 5 s ran
}

TEST(Check, SaysTheSolverTheContinuousRateBlocksAndTheSignalSizes) {
  Scratch s;
  const Outcome o = run_blockrun("--check diagrams/control/dc_motor_pi.json", kSource, s);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_HAS(o.out, "dc_motor_pi: 9 blocks, 3001 steps (dt = 0.001, t = 0 .. 3)");
  EXPECT_HAS(o.out, "\nsolver: ode45 (rtol 1e-06, atol 1e-08, max_step 0.001; events located), 2 continuous states\n");
  // Each block: its place, name and type as before, then its rate and its outputs' sizes.
  EXPECT_HAS(o.out, "1. reference (Step), continuous-rate, out 1x1\n");
  EXPECT_HAS(o.out, "3. motor (TransferFunction), continuous-rate, 2 continuous states, y 1x1: u <- voltage.out (not feedthrough)\n");
  EXPECT_HAS(o.out, "4. error (Sum), every 10 steps from step 0, out 1x1: in1 <- reference.out, in2 <- motor.y\n");
  EXPECT_HAS(o.out, "7. speed_and_reference (Mux), continuous-rate, out 2x1: in1 <- reference.out, in2 <- motor.y\n");
  EXPECT_HAS(o.out, "8. scope_speed (Scope): in <- speed_and_reference.out\n");
}

TEST(Check, SaysWhatAutoChoseAndWhy) {
  Scratch s;
  s.write("gain.json", kGain);
  const Outcome o = run_blockrun("--check gain.json", s.path(), s);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_HAS(o.out, "\nsolver: discrete (auto: no block has continuous state)\n");
  EXPECT_HAS(o.out, "1. c (Constant), out 2x1\n");
  EXPECT_HAS(o.out, "2. g (Gain), out 2x1: in <- c.out\n");
}

// 8. Times in messages: the shortest text that reads back as the same double ----------------------

TEST(Times, ARunFailureAndTheSummarySayTimesAsWritten) {
  Scratch s;
  // sqrt(0.285 - t) is not a number from t = 0.29 (step 29) on.
  s.write("sqrt.json", R"j({"blockrun": 1, "name": "sqrt", "simulation": {"dt": 0.01, "t_final": 1},
    "blocks": [{"name": "t", "type": "Clock"}, {"name": "f", "type": "Fcn", "params": {"expression": "sqrt(0.285 - u1)"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "t", "to": "f"}, {"from": "f", "to": "log"}]})j");
  const Outcome o = run_blockrun("sqrt.json --out out", s.path(), s);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_HAS(o.err, "block 'f' (Fcn)");
  EXPECT_HAS(o.err, "at step 29 (t = 0.29)");
  EXPECT_LACKS(o.err, "0.28999999999999998");
  EXPECT_HAS(o.out, "sqrt: 29 of 101 steps (t = 0 .. 0.28 s, dt = 0.01)");
  // The CSV keeps its 17 significant digits.
  EXPECT_HAS(read_text(s / "out" / "log.csv"), "\n0.28000000000000003,");
  // --check's times too (they were cut to 6 digits: 1234.57).
  const Outcome check = run_blockrun("--check sqrt.json --t-final 1234.5678", s.path(), s);
  EXPECT_HAS(check.out, "sqrt: 3 blocks, 123458 steps (dt = 0.01, t = 0 .. 1234.5678)");
  const Outcome check_long = run_blockrun("--check sqrt.json --t-final 200000", s.path(), s);
  EXPECT_HAS(check_long.out, "(dt = 0.01, t = 0 .. 200000)");  // not 2e+05
}

// 9. A run that will write a lot ------------------------------------------------------------------

TEST(LargeLogs, ARunOfMoreThanAGigabyteOfLogsSaysSoBeforeItStarts) {
  Scratch s;
  // 10^9 + 1 rows of t and one value as CSV; sqrt(-1 - t) stops the run at its first step.
  s.write("long.json", R"j({"blockrun": 1, "name": "long", "simulation": {"dt": 1e-6, "t_final": 1000},
    "blocks": [{"name": "t", "type": "Clock"}, {"name": "f", "type": "Fcn", "params": {"expression": "sqrt(-1 - u1)"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "t", "to": "f"}, {"from": "f", "to": "log"}]})j");
  const Outcome o = run_blockrun("long.json --quiet --out out", s.path(), s);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_EQ(o.err.rfind("blockrun: note: this run will write about 40 GB of logs", 0), 0u) << o.err;
  EXPECT_HAS(o.err, "log: 1000000001 rows x 2 columns (CSV)");
  EXPECT_HAS(o.err, "decimation");
  const std::size_t failed = o.err.find("blockrun: run failed: ");
  EXPECT_NE(failed, std::string::npos) << o.err;
  EXPECT_LT(o.err.find("note:"), failed);  // before the run
  // A short run says nothing.
  s.write("gain.json", kGain);
  EXPECT_EQ(run_blockrun("gain.json --quiet --out out", s.path(), s).err, "");
}

// 10. PID and TransportDelay without sample_time choose ode45 ------------------------------------

TEST(AutoSolver, APIDWithoutSampleTimeRunsContinuousUnderAuto) {
  Scratch s;
  s.write("pid.json", R"j({"blockrun": 1, "name": "pid", "simulation": {"dt": 0.1, "t_final": 1},
    "blocks": [{"name": "e", "type": "Constant", "params": {"value": 3}}, {"name": "pid", "type": "PID", "params": {"P": 0, "I": 2}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "e", "to": "pid"}, {"from": "pid", "to": "log"}]})j");
  const Outcome o = run_blockrun("--check pid.json", s.path(), s);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_HAS(o.out, "\nsolver: ode45 (auto: 'pid' (PID) has no sample_time, so it takes its continuous form; rtol 1e-06, "
                    "atol 1e-08, max_step 0.1; events located), 2 continuous states\n");
  EXPECT_HAS(o.out, "2. pid (PID), continuous-rate, 2 continuous states, u 1x1: e <- e.out\n");
  // The shipped diagrams built on a discrete PID say so.
  for (const char* diagram : {"diagrams/control/pid_antiwindup.json", "diagrams/control/gain_scheduling.json"}) {
    const Outcome shipped = run_blockrun(std::string("--check ") + diagram, kSource, s);
    ASSERT_EQ(shipped.status, 0) << shipped.err;
    EXPECT_HAS(shipped.out, "\nsolver: discrete\n");
  }
}

// 10. An algebraic loop solved: said once on stderr -------------------------------------------------

TEST(AlgebraicLoop, ASolvedLoopIsSaidOnceOnStderrAndTheRunGoesOn) {
  Scratch s;
  // y = 3 (u - y), u = 2: y = 1.5.
  s.write("loop.json", R"({"blockrun": 1, "name": "loop",
    "simulation": {"dt": 0.1, "t_final": 1, "algebraic_loops": "solve"},
    "blocks": [{"name": "u", "type": "Constant", "params": {"value": 2}},
               {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
               {"name": "y", "type": "Gain", "params": {"gain": 3}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "u", "to": "e.in1"}, {"from": "e", "to": "y"}, {"from": "y", "to": ["e.in2", "log"]}]})");
  const Outcome o = run_blockrun("loop.json --quiet --out out", s.path(), s);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "blockrun: algebraic loop e -> y -> e solved at e.in2 (Newton)\n");
  const std::string log = read_text(s.path() / "out" / "log.csv");
  EXPECT_HAS(log, "\n1,1.5\n");
  // Without "solve" the same loop is refused, and the hint says how to have it solved.
  std::string text = read_text(s.path() / "loop.json");
  text.replace(text.find(R"(, "algebraic_loops": "solve")"), std::string(R"(, "algebraic_loops": "solve")").size(), "");
  s.write("refused.json", text);
  const Outcome refused = run_blockrun("refused.json --quiet --out out2", s.path(), s);
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_HAS(refused.err, "algebraic loop: y -> e -> y");
  EXPECT_HAS(refused.err, R"("algebraic_loops": "solve")");
}

TEST(AlgebraicLoop, ALoopWithoutASolutionExitsOneNamingItsBlocksAndTheTime) {
  Scratch s;
  s.write("stuck.json", R"J({"blockrun": 1, "name": "stuck",
    "simulation": {"dt": 0.125, "t_final": 1, "algebraic_loops": "solve"},
    "blocks": [{"name": "f", "type": "Fcn", "params": {"expression": "u1 + (t > 0.25)*(1 + 0.5*sin(u1))"}},
               {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "f", "to": ["f", "log"]}]})J");
  const Outcome o = run_blockrun("stuck.json --quiet --out out", s.path(), s);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_HAS(o.err, "blockrun: algebraic loop f -> f solved at f.in (Newton)\n");
  EXPECT_HAS(o.err, "block 'f' (Fcn): algebraic loop f -> f solved at f.in failed at step 3 (t = 0.375): it did not "
                    "converge in 50 Newton iterations");
}
