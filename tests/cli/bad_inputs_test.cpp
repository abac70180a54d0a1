// The real `blockrun` binary on a catalogue of bad inputs (tests/cli/bad/): each is refused with
// exit status 2 (or fails with 1 during the run), and stderr says what, where (file:line, block,
// port, parameter) and, where a near name exists, what was meant. Nothing crashes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace blockrun::test::cli;
using blockrun::test::read_text;

const fs::path kBad = fs::path(BLOCKRUN_SOURCE_DIR) / "tests" / "cli" / "bad";

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

using blockrun::test::TempDir;

// Runs blockrun with `args` (already quoted) in the folder tests/cli/bad, so messages name the
// files as given, relative to it.
Outcome run_blockrun(const std::string& args, const fs::path& scratch) { return run_blockrun_in(kBad, args, scratch); }

// True when `text` holds `wanted`, or one of its alternatives written "a || b".
bool contains_any(const std::string& text, const std::string& wanted) {
  std::size_t start = 0;
  while (true) {
    const std::size_t bar = wanted.find(" || ", start);
    if (text.find(wanted.substr(start, bar == std::string::npos ? std::string::npos : bar - start)) != std::string::npos)
      return true;
    if (bar == std::string::npos) return false;
    start = bar + 4;
  }
}

struct Case {
  std::string name;    // the test's name; also the diagram file <name>.json unless args say otherwise
  std::string args;    // extra arguments; "{}" stands for the diagram file
  int status;          // expected exit status
  std::vector<std::string> expected;  // substrings of stderr
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

const std::vector<Case>& catalogue() {
  static const std::vector<Case> cases = {
      {"malformed_json", "{}", 2, {"malformed_json.json:4:", "malformed JSON"}},
      // Events (docs/diagram-format.md#events): the simulation keys.
      {"zero_crossing_fixed_step", "{}", 2,
       {"zero_crossing_fixed_step.json:4:", "simulation.zero_crossing has no use with the solver 'ode4'", "ode45, cvode",
        "tested at grid times"}},
      {"zero_crossing_not_boolean", "{}", 2,
       {"zero_crossing_not_boolean.json:4:", "simulation.zero_crossing must be true or false, found \"on\""}},
      {"max_consecutive_events_zero", "{}", 2,
       {"max_consecutive_events_zero.json:4:", "simulation.max_consecutive_events must be a whole number >= 1, found 0",
        "default 1000"}},
      // Algebraic loops (docs/diagram-format.md#algebraic-loops).
      {"algebraic_loops_unknown", "{}", 2,
       {"algebraic_loops_unknown.json:4:", "simulation.algebraic_loops must be \"error\" or \"solve\", found \"slove\"",
        "did you mean 'solve'?"}},
      {"top_not_object", "{}", 2, {"top_not_object.json:1", "must be a JSON object", "array"}},
      {"wrong_version", "{}", 2, {"wrong_version.json:2", "format version 2", "\"blockrun\": 1"}},
      {"unknown_block_type", "{}", 2,
       {"unknown_block_type.json:6", "block 'g'", "unknown block type 'Gian'", "did you mean 'Gain'?"}},
      {"unknown_param", "{}", 2,
       {"unknown_param.json:7", "block 'g' (Gain)", "parameter 'gian'", "did you mean 'gain'?"}},
      {"bad_param_type", "{}", 2,
       {"bad_param_type.json:7", "block 'g' (Gain)", "parameter 'gain'", "expected a number", "boolean"}},
      {"unknown_dollar_param", "{}", 2,
       {"unknown_dollar_param.json:8", "block 'g' (Gain)", "parameter 'gain'", "unknown parameter '$Kpp'",
        "did you mean 'Kp'?"}},
      {"bad_expression", "{}", 2, {"bad_expression.json:7", "block 'g' (Gain)", "parameter 'gain'", "2*(pi"}},
      {"division_by_zero", "{}", 2,
       {"division_by_zero.json:8", "block 'g' (Gain)", "parameter 'gain'", "\"1/$L\"", "divides by zero"}},
      // Refused while parsing the JSON, before blocks exist: the file, line and column of the number.
      {"non_finite", "{}", 2, {"non_finite.json:6:", "1e309", "not finite", "\"inf\""}},
      {"unknown_port", "{}", 2,
       {"unknown_port.json:12", "block 's' (Sum)", "'inn2'", "did you mean 'in2'?"}},
      {"unconnected_input", "{}", 2,
       {"unconnected_input.json:6", "block 's' (Sum)", "port 'in2'", "not connected", "s.in2"}},
      {"two_sources", "{}", 2,
       {"two_sources.json:11", "block 'log' (ToWorkspace)", "port 'in'", "two sources", "'a' (line 10)", "'b'"}},
      {"duplicate_names", "{}", 2, {"duplicate_names.json:7", "duplicate block name 'a'", "line 5"}},
      {"size_mismatch", "{}", 2,
       {"size_mismatch.json:7", "block 'err' (Sum)", "port 'in2'", "'pos.out'", "2x1", "in1", "'ref.out'", "3x1"}},
      {"algebraic_loop", "{}", 2,
       {"algebraic_loop.json:", "algebraic loop",
        "err -> Kp -> plant -> err || Kp -> plant -> err -> Kp || plant -> err -> Kp -> plant",
        "\"algebraic_loops\": \"solve\""}},
      {"missing_data_file", "{}", 2,
       {"missing_data_file.json:6", "block 'xd' (FromWorkspace)", "parameter 'file'", "no_such_file.csv"}},
      {"csv_ragged", "{}", 2, {"csv_ragged.csv:3", "block 'xd'"}},
      {"csv_not_number", "{}", 2, {"csv_not_number.csv:3:", "abc", "block 'xd'"}},
      {"csv_nan", "{}", 2, {"csv_nan.csv:4:", "NaN", "block 'xd'"}},
      {"csv_time_not_increasing", "{}", 2, {"csv_time_not_increasing.csv:4:", "increasing", "block 'xd'"}},
      {"mat_not_a_mat_file", "{}", 2,
       {"mat_not_a_mat_file.mat", "is not a MAT-file", "block 'xd' (FromWorkspace)", "parameter 'file'"}},
      {"mat_unknown_variable", "{}", 2,
       {"mat_unknown_variable.json:6", "block 'xd' (FromWorkspace)", "parameter 'variable'", "circle.mat",
        "has no variable 'circel'", "did you mean 'circle'?"}},
      {"bad_log_format", "good.json --format matt", 2, {"--format", "'matt'", "did you mean 'mat'?"}},
      {"dt_not_positive", "{}", 2, {"dt_not_positive.json:3", "dt must be > 0"}},
      {"t_final_before_start", "{}", 2, {"t_final_before_start.json:4", "before t_start"}},
      {"sample_time_not_multiple", "{}", 2,
       {"sample_time_not_multiple.json:6", "block 'clk' (Clock)", "sample_time", "0.015", "multiple of dt"}},
      {"offset_not_below_period", "{}", 2,
       {"offset_not_below_period.json:7", "block 'log' (ToWorkspace)", "sample_time", "offset < period"}},
      {"unknown_key_block", "{}", 2, {"unknown_key_block.json:7", "unknown key 'sampletime'", "did you mean 'sample_time'?"}},
      {"unknown_key_top", "{}", 2, {"unknown_key_top.json:8", "unknown key 'link'", "did you mean 'links'?"}},
      {"error_in_subsystem", "{}", 2,
       {"error_in_subsystem.json:10", "block 'jac/inv' (Product)", "port 'in2'", "3x1", "'v.out'", "2x2", "'jac/J.out'"}},
      {"unknown_set_name", "good.json --set Kx=3", 2, {"--set", "'Kx'", "did you mean 'K'?"}},
      {"set_bad_size", "good.json --set 'q0=[[1,2],[3,4]]' --set 'K=[1,2,3]'", 2,
       {"good.json:8", "block 'g' (Gain)", "'c.out'", "2x2", "3x1"}},
      {"unknown_option", "good.json --outt somewhere", 2, {"unknown option '--outt'", "did you mean '--out'?"}},
      {"missing_diagram_file", "no_such_diagram.json", 2, {"no_such_diagram.json", "cannot open"}},
      {"t_final_option_not_a_number", "good.json --t-final abc", 2, {"command line", "--t-final", "abc"}},
      {"set_without_value", "good.json --set K", 2, {"command line", "--set needs NAME=VALUE", "'K'"}},
      {"describe_unknown_type", "--describe Gian", 2, {"unknown block type 'Gian'", "did you mean 'Gain'?"}},
      // The discrete blocks, random sources and seeds.
      {"random_negative_std", "{}", 2,
       {"random_negative_std.json:6", "block 'noise' (RandomNumber)", "parameter 'std'", "must be >= 0, found -0.5",
        "did you mean 0.5?"}},
      {"uniform_min_not_below_max", "{}", 2,
       {"uniform_min_not_below_max.json:6", "block 'u' (UniformRandomNumber)", "parameter 'max'",
        "min = 2 and max = 2 (element 2)", "min < max"}},
      {"negative_seed", "{}", 2,
       {"negative_seed.json:4", "simulation.seed must be a whole number >= 0, found -3", "--seed"}},
      {"negative_block_seed", "{}", 2,
       {"negative_block_seed.json:6", "block 'noise' (RandomNumber)", "parameter 'seed'", "found -2"}},
      {"seed_option_negative", "good.json --seed -3", 2, {"command line", "--seed", "'-3'", "whole number >= 0"}},
      {"seed_option_fractional", "good.json --seed 1.5", 2, {"command line", "--seed", "'1.5'"}},
      {"dtf_denominator_leading_zero", "{}", 2,
       {"dtf_denominator_leading_zero.json:7", "block 'H' (DiscreteTransferFunction)", "parameter 'denominator'",
        "starts with 0", "drop the leading zero"}},
      {"dtf_improper", "{}", 2,
       {"dtf_improper.json:7", "block 'H' (DiscreteTransferFunction)", "parameter 'numerator'", "degree 2",
        "denominator's 1", "not proper"}},
      {"dss_inconsistent_sizes", "{}", 2,
       {"dss_inconsistent_sizes.json:8", "block 'plant' (DiscreteStateSpace)", "parameter 'B'", "3x1", "'A'", "2x2"}},
      // URDF robots (docs/diagram-format.md#51-urdf-robots): each refusal names the file, its line and the joint or link.
      {"urdf_malformed", "{}", 2, {"urdf_malformed.urdf:6", "not well-formed XML"}},
      {"urdf_mimic", "{}", 2, {"urdf_mimic.urdf:7", "joint 'finger'", "mimic"}},
      {"urdf_floating", "{}", 2, {"urdf_floating.urdf:5", "joint 'j1'", "floating"}},
      {"urdf_planar", "{}", 2, {"urdf_planar.urdf:5", "joint 'j1'", "planar"}},
      {"urdf_branching", "{}", 2, {"urdf_tree.urdf:4", "branches at link 'a'", "tip_link", "tip_c", "d"}},
      // A tip_link the file lacks is the diagram's mistake: refused where the diagram writes it.
      {"urdf_unknown_tip", "{}", 2,
       {"urdf_unknown_tip.json:11:", "robot 'r', field 'tip_link'", "unknown link 'tip_d'",
        "the URDF file urdf_tree.urdf has the links base_link, a, b, c, tip_c, d", "did you mean 'tip_c'?"}},
      {"urdf_no_moving_joint", "{}", 2, {"urdf_tree.urdf:12", "joint 'jtip'", "no moving joint"}},
      {"euler_singular", "{}", 1, {"block 'fk' (DirectKinematics)", "t = 1", "pitch = +-pi/2"}},
      // Parameters are resolved whether a block uses them or not, each refused at its own line.
      {"param_cycle_unused", "{}", 2,
       {"param_cycle_unused.json:5:", "parameter 'a': is defined in terms of itself: a -> b -> a"}},
      {"param_unknown_unused", "{}", 2,
       {"param_unknown_unused.json:5:", "parameter 'Ki'", "unknown parameter '$Kpp'", "did you mean 'Kp'?"}},
      // Simulink's special sample times: what they mean there, and that here one leaves sample_time out.
      {"sample_time_inherited", "{}", 2,
       {"sample_time_inherited.json:6:", "block 'clk' (Clock)", "sample_time -1 is Simulink's \"inherited\"",
        "leave \"sample_time\" out", "base rate dt"}},
      {"sample_time_continuous", "{}", 2,
       {"sample_time_continuous.json:7:", "block 'g' (Gain)", "sample_time 0 is Simulink's \"continuous\"",
        "continuous-rate when it has no sample_time", "leave \"sample_time\" out"}},
      // A port beyond the count a parameter sets is refused naming that parameter, not as a typo.
      {"sum_third_input", "{}", 2,
       {"sum_third_input.json:11:", "block 'x' (Sum)", "port 'in3'", "Sum 'x' has 2 inputs (signs: \"++\")",
        "add a '+' or '-' to `signs` for a third input"}},
      {"solver_swapped_digits", "{}", 2, {"solver_swapped_digits.json:4:", "'ode54'", "did you mean 'ode45'?"}},
      // Names from Simulink and bdsim are answered with blockrun's type.
      {"unknown_type_simulink", "{}", 2,
       {"unknown_type_simulink.json:7:", "block 'plant'", "unknown block type 'Transfer Fcn'",
        "Simulink's 'Transfer Fcn' is blockrun's TransferFunction"}},
      {"unknown_type_bdsim", "{}", 2,
       {"unknown_type_bdsim.json:7:", "block 'f'", "unknown block type 'FUNCTION'", "bdsim's FUNCTION is blockrun's Fcn"}},
      {"unknown_type_bdsim_sampled", "{}", 2,
       {"unknown_type_bdsim_sampled.json:7:", "unknown block type 'INTEGRATOR_S'",
        "bdsim's INTEGRATOR_S is blockrun's DiscreteIntegrator"}},
      // Two rows at one time are a jump; a third is refused at its line.
      {"csv_time_three_equal", "{}", 2,
       {"csv_time_three_equal.csv:5:1", "block 'xd' (FromWorkspace)", "time 0.5 is the third row at that time",
        "two samples at one time make a jump"}},
      {"describe_simulink_name", "--describe 'Discrete-Time Integrator'", 2,
       {"unknown block type 'Discrete-Time Integrator'", "is blockrun's DiscreteIntegrator"}},
  };
  return cases;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, IsRefusedWithWhatAndWhere) {
  const Case& c = GetParam();
  TempDir scratch;
  std::string args = c.args;
  if (const auto at = args.find("{}"); at != std::string::npos) args.replace(at, 2, quote(c.name + ".json"));
  args += " --quiet --out " + quote((scratch.path() / "out").string());
  const Outcome o = run_blockrun(args, scratch.path());
  EXPECT_EQ(o.signal, 0) << "blockrun was killed by signal " << o.signal << "\nstderr: " << o.err;
  EXPECT_TRUE(o.status == 0 || o.status == 1 || o.status == 2) << "exit status " << o.status;
  EXPECT_EQ(o.status, c.status) << "stderr: " << o.err;
  for (const auto& s : c.expected) EXPECT_TRUE(contains_any(o.err, s)) << "expected '" << s << "' in: " << o.err;
  // One message, starting with "blockrun: error:"; nothing on stdout for a refusal.
  // (a run that fails, exit 1, says so instead)
  EXPECT_EQ(o.err.rfind(c.status == 1 ? "blockrun: run failed: " : "blockrun: error: ", 0), 0u) << o.err;
  if (c.status == 2) EXPECT_EQ(o.out, "") << o.out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

TEST(BadInputs, EveryFileInTheFolderIsInTheCatalogue) {
  // So a bad diagram added to tests/cli/bad is not silently left untested.
  std::vector<std::string> named;
  for (const auto& c : catalogue()) named.push_back(c.name + ".json");
  named.push_back("good.json");
  named.push_back("singular_midway.json");
  named.push_back("good_random.json");
  for (const auto& entry : fs::directory_iterator(kBad)) {
    if (entry.path().extension() != ".json") continue;
    const std::string file = entry.path().filename().string();
    EXPECT_NE(std::find(named.begin(), named.end(), file), named.end()) << file << " is not in the catalogue";
  }
  EXPECT_GE(catalogue().size(), 24u);
}

TEST(GoodInput, RunsAndWritesItsLog) {
  TempDir scratch;
  const Outcome o = run_blockrun("good.json --quiet --out " + quote((scratch.path() / "out").string()), scratch.path());
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const auto lines = read_lines(scratch.path() / "out" / "log.csv");
  ASSERT_EQ(lines.size(), 12u);  // header + 11 steps
  EXPECT_EQ(lines[0], "t,log_1,log_2");
  EXPECT_EQ(lines[1], "0,2,4");
}

TEST(GoodInput, SetAndTFinalOnTheCommandLine) {
  TempDir scratch;
  const Outcome o = run_blockrun("good.json --quiet --set K=10 --set 'q0=[0.5, 1]' --t-final 0.5 --out " +
                                     quote((scratch.path() / "out").string()),
                                 scratch.path());
  ASSERT_EQ(o.status, 0) << o.err;
  const auto lines = read_lines(scratch.path() / "out" / "log.csv");
  ASSERT_EQ(lines.size(), 7u);  // header + k = 0..5
  EXPECT_EQ(lines[1], "0,5,10");
  EXPECT_EQ(lines[6], "0.5,5,10");
}

TEST(GoodInput, SeedOnTheCommandLineReplacesTheDiagramsSeed) {
  // good_random.json has simulation.seed 1: --seed 1 gives its run bit for bit, --seed 2 another.
  auto log_with = [](const std::string& seed) {
    TempDir scratch;
    const Outcome o = run_blockrun("good_random.json --quiet" + seed + " --out " + quote((scratch.path() / "out").string()),
                                   scratch.path());
    EXPECT_EQ(o.status, 0) << o.err;
    return read_text(scratch.path() / "out" / "log.csv");
  };
  const std::string own = log_with(""), one = log_with(" --seed 1"), two = log_with(" --seed 2");
  EXPECT_EQ(std::count(own.begin(), own.end(), '\n'), 12);  // header + 11 steps
  EXPECT_EQ(own, one);
  EXPECT_NE(own, two);
  EXPECT_EQ(two, log_with(" --seed 2"));
}

TEST(GoodInput, CheckPrintsTheExecutionOrder) {
  TempDir scratch;
  const Outcome o = run_blockrun("--check good.json", scratch.path());
  ASSERT_EQ(o.status, 0) << o.err;
  const auto c = o.out.find("1. c (Constant)"), g = o.out.find("2. g (Gain)"), l = o.out.find("3. log (ToWorkspace)");
  EXPECT_NE(c, std::string::npos) << o.out;
  EXPECT_NE(g, std::string::npos) << o.out;
  EXPECT_NE(l, std::string::npos) << o.out;
}

TEST(RunFailure, SingularMatrixMidwayStopsWithLogsUpToTheStep) {
  // M(t) = [[1, 0], [0, 1 - 2t]], dt = 0.1: singular at k = 5 (t = 0.5). solve = inv(M) * [1; 1].
  TempDir scratch;
  const fs::path out = scratch.path() / "out";
  const Outcome o = run_blockrun("singular_midway.json --quiet --out " + quote(out.string()), scratch.path());
  EXPECT_EQ(o.signal, 0);
  ASSERT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("blockrun: run failed: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("singular_midway.json:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("block 'solve' (Product)"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("singular"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("step 5"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("t = 0.5"), std::string::npos) << o.err;
  // The log holds k = 0..4 exactly: x = [1, 1/(1 - 2t)].
  const auto lines = read_lines(out / "x.csv");
  ASSERT_EQ(lines.size(), 6u) << read_text(out / "x.csv");
  EXPECT_EQ(lines[0], "t,x_1,x_2");
  EXPECT_EQ(lines[1], "0,1,1");
  EXPECT_EQ(lines[5].substr(0, lines[5].find(',')), "0.40000000000000002");
  const double x2 = std::stod(lines[5].substr(lines[5].rfind(',') + 1));
  EXPECT_NEAR(x2, 1 / (1 - 2 * 0.4), 1e-12);
  // The summary says how far it got.
  EXPECT_NE(o.out.find("5 of 11 steps"), std::string::npos) << o.out;
}

}  // namespace
