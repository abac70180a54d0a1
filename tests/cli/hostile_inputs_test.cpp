// Hostile inputs: files whose size drives the work, run through the real binary under
// a CPU-time limit (ulimit -t) and, outside the sanitizer build, an address-space limit (ulimit
// -v). Each input below took, before its fix, far more than the limit (minutes to hours of CPU,
// or gigabytes, or a stack overflow); after it, a fraction of a second and a few tens of MB. The
// assertions are on what blockrun answers (exit status, the message, its file:line:column), which
// a process killed by a limit cannot give.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace blockrun::test::cli;
using blockrun::test::read_text;

using Scratch = blockrun::test::TempDir;

// `blockrun --check FILE` in FILE's folder, under 20 s of CPU and 1 GB of address space.
Outcome check(const Scratch& scratch, const std::string& file) {
  std::string limits = "ulimit -t 20";
  if (!kSanitized) limits += " && ulimit -v 1000000";
  return run_blockrun_in(scratch.path(), "--check " + quote(file), scratch.path(), limits);
}

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kHead = R"({"blockrun": 1, "simulation": {"dt": 0.1, "t_final": 0}, )";

#define EXPECT_REFUSED(o, words)                                                                 \
  do {                                                                                           \
    EXPECT_EQ((o).signal, 0) << "killed by signal " << (o).signal << " (a limit?)";              \
    EXPECT_EQ((o).status, 2) << (o).err.substr(0, 2000);                                         \
    EXPECT_NE((o).err.find(words), std::string::npos) << (o).err.substr(0, 2000);                \
    EXPECT_EQ((o).err.find("bad_alloc"), std::string::npos) << (o).err.substr(0, 2000);          \
  } while (0)

TEST(HostileInputs, FourHundredThousandNestedArraysAreRefusedAtTheLimit) {
  // The issue's file: 800 KB, one parameter a number in 400,000 arrays. Before: > 60 s and
  // > 10 GB (a JSON pointer per level per value). The root object and "parameters" are levels 1
  // and 2, so the 255th '[' opens level 257.
  Scratch s;
  const std::string head = kHead + R"("parameters": {"x": )";
  s.write("deep.json", head + repeat("[", 400000) + "1" + repeat("]", 400000) + R"(}, "blocks": []})");
  const Outcome o = check(s, "deep.json");
  EXPECT_REFUSED(o, "deep.json:1:" + std::to_string(head.size() + 255) + ": arrays and objects nested more than 256 deep");
}

TEST(HostileInputs, ALongKeyOverManyValuesCostsItsBytesOnce) {
  // A 100 KB name over 100,000 array elements: a table keyed by full JSON pointers held 10 GB.
  Scratch s;
  const std::string name(100000, 'a');
  s.write("long_key.json", kHead + R"("parameters": {")" + name + R"(": [)" + repeat("0,", 99999) + "0]},\n" +
                               R"( "blocks": [], "zzz": 1})");
  const Outcome o = check(s, "long_key.json");
  EXPECT_REFUSED(o, "long_key.json:2:");
  EXPECT_NE(o.err.find("unknown key 'zzz' in the diagram"), std::string::npos) << o.err.substr(0, 2000);
}

TEST(HostileInputs, AnObjectOfManyKeysIsReadInLinearTime) {
  // 200,000 parameters: the ordered object's own lookup (for duplicate keys) is linear, n^2 in all.
  Scratch s;
  std::string parameters;
  for (int i = 0; i < 200000; ++i) parameters += (i ? ", \"p" : "\"p") + std::to_string(i) + "\": 0";
  s.write("many_keys.json", kHead + R"("parameters": {)" + parameters + "},\n" +
                                R"( "blocks": [{"name": "g", "type": "Gian"}]})");
  const Outcome o = check(s, "many_keys.json");
  EXPECT_REFUSED(o, "many_keys.json:2:");
  EXPECT_NE(o.err.find("did you mean 'Gain'?"), std::string::npos) << o.err.substr(0, 2000);
}

TEST(HostileInputs, AMillionLetterNameDoesNotOverflowTheStack) {
  // std::regex recursed once per character: a long block name or $NAME was a stack overflow.
  Scratch s;
  const std::string name(1000000, 'b');
  s.write("long_name.json", kHead + R"("blocks": [{"name": ")" + name + R"(", "type": "Gian"}]})");
  Outcome o = check(s, "long_name.json");
  EXPECT_REFUSED(o, "unknown block type 'Gian'");
  s.write("long_reference.json", kHead + R"("parameters": {"K": 2}, "blocks": [)" +
                                     R"({"name": "g", "type": "Gain", "params": {"gain": "$)" + name + R"("}}]})");
  o = check(s, "long_reference.json");
  EXPECT_REFUSED(o, "unknown parameter '$bbbb");
}

TEST(HostileInputs, AnUnexpectedStringOfBackslashesIsLocatedInLinearTime) {
  // Locating the opening quote counted the backslashes before every character: n^2.
  Scratch s;
  const std::string head = kHead + R"("parameters": {"x": [1 )";
  s.write("backslashes.json", head + "\"" + repeat("\\\\", 200000) + "\"]}, \"blocks\": []}");
  const Outcome o = check(s, "backslashes.json");
  EXPECT_REFUSED(o, "backslashes.json:1:" + std::to_string(head.size() + 1) + ": malformed JSON");
}

TEST(HostileInputs, ACsvOfManyColumnsSelectsThemInLinearTime) {
  // 200,000 columns, all selected in reverse order: a pass over the header per wanted column.
  Scratch s;
  const int n = 200000;
  std::string header = "t", row = "0", columns;
  for (int j = n - 1; j >= 0; --j) {
    header += ",c" + std::to_string(n - 1 - j);
    row += ",1";
    columns += (j == n - 1 ? "\"c" : ", \"c") + std::to_string(j) + "\"";
  }
  s.write("wide.csv", header + "\n" + row + "\n");
  s.write("wide.json", kHead + R"("blocks": [{"name": "xd", "type": "FromWorkspace", "params": {"file": "wide.csv", "columns": [)" +
                           columns + R"(]}}, {"name": "log", "type": "ToWorkspace"}], "links": [{"from": "xd", "to": "log"}]})");
  const Outcome o = check(s, "wide.json");
  EXPECT_EQ(o.signal, 0) << "killed by signal " << o.signal;
  EXPECT_EQ(o.status, 0) << o.err.substr(0, 2000);
  EXPECT_NE(o.out.find("xd (FromWorkspace)"), std::string::npos) << o.out.substr(0, 2000);
}

TEST(HostileInputs, ALongColumnNameIsNotCopiedPerRow) {
  // A 1 MB column name over 20,000 rows: the name was copied into a message text per field.
  Scratch s;
  std::string csv = "t," + std::string(1000000, 'x') + "\n";
  for (int i = 0; i < 20000; ++i) csv += std::to_string(i) + ",0\n";
  csv += "20000,oops\n";
  s.write("long_header.csv", csv);
  s.write("long_header.json", kHead + R"("blocks": [{"name": "xd", "type": "FromWorkspace", "params": {"file": "long_header.csv"}}]})");
  const Outcome o = check(s, "long_header.json");
  EXPECT_REFUSED(o, "long_header.csv:20002:2:");
  EXPECT_NE(o.err.find("'oops' is not a number"), std::string::npos) << o.err.substr(0, 300);
}

// ---------------------------------------------------------------------------------------------
// Names and paths in a diagram or a sweep file that say "elsewhere": whatever they say, blockrun
// writes only under the out folder (docs/diagram-format.md#what-a-diagram-reads-and-writes). Each
// test runs blockrun in <tree>/work/here and lists the whole tree before and after.

// Every file and folder under `root`, relative to it.
std::set<std::string> tree(const fs::path& root) {
  std::set<std::string> paths;
  for (const auto& entry : fs::recursive_directory_iterator(root)) paths.insert(fs::relative(entry.path(), root).string());
  return paths;
}

struct Written {
  Outcome outcome;
  std::vector<std::string> made;  // the paths under the tree that the run made
};

// `blockrun ARGS` in <tree>/work/here (its stdout and stderr kept outside the tree).
Written run_in_tree(const Scratch& root, const std::string& args) {
  fs::create_directories(root / "work/here");
  const Scratch scratch;
  const std::set<std::string> before = tree(root.path());
  Written w;
  w.outcome = run_blockrun_in(root / "work/here", args, scratch.path(), "ulimit -t 60");
  for (const std::string& p : tree(root.path()))
    if (!before.count(p)) w.made.push_back(p);
  return w;
}

// Every path made is `folder`, inside it, or one of its parents.
void expect_all_under(const Written& w, const std::string& folder) {
  EXPECT_FALSE(w.made.empty()) << "nothing written; " << w.outcome.err;
  for (const std::string& p : w.made) {
    const bool inside = p == folder || p.rfind(folder + "/", 0) == 0 || folder.rfind(p + "/", 0) == 0;
    EXPECT_TRUE(inside) << "wrote " << p << ", outside " << folder;
  }
}

bool made(const Written& w, const std::string& path) {
  for (const std::string& p : w.made)
    if (p == path) return true;
  return false;
}

std::string logging_diagram(const std::string& name_json) {
  return kHead + R"("name": )" + name_json + R"(, "blocks": [{"name": "c", "type": "Constant", "params": {"value": 1}},
 {"name": "log", "type": "ToWorkspace"}], "links": [{"from": "c", "to": "log"}]})";
}

TEST(HostileNames, ADiagramNameThatIsAPathIsOneFolderUnderOut) {
  // The default out folder is out/<name>: absolute names, .. and a NUL (where the system's path ends)
  // each give one folder under out/.
  Scratch root;
  const std::string absolute = (root / "elsewhere").string();
  std::string absolute_folder = absolute;
  for (char& c : absolute_folder)
    if (c == '/') c = '_';
  const struct {
    std::string name_json, folder;
  } cases[] = {{R"("../../../x")", ".._.._.._x"}, {'"' + absolute + '"', absolute_folder},
               {R"("a/../../b")", "a_.._.._b"},    {R"("..")", "_"},
               {R"("..\u0000")", ".._"},           {R"("...")", "_"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name_json);
    root.write("work/here/d.json", logging_diagram(c.name_json));
    const Written w = run_in_tree(root, "d.json --report");
    EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
    expect_all_under(w, "work/here/out/" + c.folder);
    EXPECT_TRUE(made(w, "work/here/out/" + c.folder + "/log.csv"));
    EXPECT_TRUE(made(w, "work/here/out/" + c.folder + "/index.html"));
    EXPECT_NE(w.outcome.out.find(" in out/" + c.folder + "/:"), std::string::npos) << w.outcome.out;
    for (const char* elsewhere : {"x", "elsewhere", "work/b", "work/here/b"}) EXPECT_FALSE(fs::exists(root / elsewhere)) << elsewhere;
    fs::remove_all(root / "work/here/out");
  }
}

// A control character in a diagram's text (JSON writes ESC as \u001b) would reach the terminal
// as an escape sequence (recolour, retitle the window, move the cursor): blockrun prints it as
// \x1b in the summary, --check and its messages.
TEST(HostileNames, ControlCharactersInADiagramReachTheTerminalAsText) {
  Scratch root;
  root.write("work/here/d.json", logging_diagram(R"("a\u001b]0;title\u0007b")"));
  const Written run = run_in_tree(root, "d.json");
  EXPECT_EQ(run.outcome.status, 0) << run.outcome.err;
  EXPECT_EQ(run.outcome.out.find('\x1b'), std::string::npos) << run.outcome.out;
  EXPECT_NE(run.outcome.out.find("a\\x1b]0;title\\x07b: "), std::string::npos) << run.outcome.out;
  const Written checked = run_in_tree(root, "--check d.json");
  EXPECT_NE(checked.outcome.out.find("a\\x1b]0;title\\x07b: "), std::string::npos) << checked.outcome.out;

  root.write("work/here/bad.json", kHead + R"("blocks": [{"name": "c", "type": "Gain\u001b[2J"}]})");
  const Written refused = run_in_tree(root, "bad.json");
  EXPECT_EQ(refused.outcome.status, 2);
  EXPECT_EQ(refused.outcome.err.find('\x1b'), std::string::npos) << refused.outcome.err;
  EXPECT_NE(refused.outcome.err.find("Gain\\x1b[2J"), std::string::npos) << refused.outcome.err;
}

TEST(HostileNames, DrawWritesTheDiagramsPictureInDirWhateverItsName) {
  // --draw wrote DIR/<name>.svg from the name as given: "../../../x" went three folders up.
  if (!blockrun::test::have_program("dot")) GTEST_SKIP() << "needs Graphviz's dot";
  Scratch root;
  root.write("work/here/d.json", logging_diagram(R"("../../../x")"));
  Written w = run_in_tree(root, "--draw d.json --out pictures");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/pictures");
  EXPECT_TRUE(made(w, "work/here/pictures/.._.._.._x.svg"));
  EXPECT_TRUE(made(w, "work/here/pictures/.._.._.._x.png"));
  EXPECT_NE(w.outcome.out.find("wrote pictures/.._.._.._x.svg"), std::string::npos) << w.outcome.out;
  w = run_in_tree(root, "--draw d.json");  // the default DIR, out/<name>
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/out/.._.._.._x");
  EXPECT_TRUE(made(w, "work/here/out/.._.._.._x/.._.._.._x.svg"));
  for (const char* elsewhere : {"x.svg", "x.png", "work/x.svg", "work/x.png"}) EXPECT_FALSE(fs::exists(root / elsewhere)) << elsewhere;
  // A name ending in a backslash escaped the closing quote of dot's string: dot refused its input.
  root.write("work/here/d.json", logging_diagram(R"("back\\")"));
  w = run_in_tree(root, "--draw d.json --out pictures");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  EXPECT_TRUE(made(w, "work/here/pictures/back_.svg"));
}

TEST(HostileNames, ASinkInASubsystemFileIsNamedByTheBlocksNotByTheFilesName) {
  // The subsystem's file calls itself "../escape"; its sink's log is DIR/<subsystem block>.<sink>.
  Scratch root;
  root.write("work/here/parts/inner.json", R"({"blockrun": 1, "name": "../escape",
 "blocks": [{"name": "u", "type": "Inport"}, {"name": "log", "type": "ToWorkspace"}],
 "links": [{"from": "u", "to": "log"}]})");
  root.write("work/here/top.json", kHead + R"("name": "top", "blocks": [{"name": "c", "type": "Constant", "params": {"value": 1}},
 {"name": "sub", "type": "Subsystem", "params": {"diagram": "parts/inner.json"}}], "links": [{"from": "c", "to": "sub"}]})");
  Written w = run_in_tree(root, "top.json --format mat");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/out/top");
  EXPECT_TRUE(made(w, "work/here/out/top/sub.log.mat"));
  w = run_in_tree(root, "top.json --out o");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/o");
  EXPECT_TRUE(made(w, "work/here/o/sub.log.csv"));
  for (const char* elsewhere : {"work/escape", "work/here/escape", "work/here/parts/escape"}) EXPECT_FALSE(fs::exists(root / elsewhere));
}

TEST(HostileNames, ABlockNameThatIsAPathIsRefusedSayingWhereAndWhatToWrite) {
  // Sinks are named by their blocks' paths; a block's name is letters, digits and _, also inside a
  // subsystem's file.
  Scratch root;
  root.write("work/here/d.json", kHead + "\n" + R"("blocks": [{"name": "c", "type": "Constant", "params": {"value": 1}},
 {"name": "../../x", "type": "ToWorkspace"}], "links": [{"from": "c", "to": "../../x"}]})");
  Written w = run_in_tree(root, "d.json");
  EXPECT_REFUSED(w.outcome, "d.json:3:9: block name '../../x' may use only letters, digits and _ (did you mean '______x'?)");
  EXPECT_TRUE(w.made.empty());
  root.write("work/here/parts/inner.json", "{\"blockrun\": 1,\n" + std::string(R"( "blocks": [{"name": "u", "type": "Inport"}, {"name": "/tmp/x", "type": "ToWorkspace"}],
 "links": [{"from": "u", "to": "/tmp/x"}]})"));
  root.write("work/here/top.json", kHead + R"("blocks": [{"name": "c", "type": "Constant", "params": {"value": 1}},
 {"name": "sub", "type": "Subsystem", "params": {"diagram": "parts/inner.json"}}], "links": [{"from": "c", "to": "sub"}]})");
  w = run_in_tree(root, "top.json");
  EXPECT_REFUSED(w.outcome, "parts/inner.json:2:");
  EXPECT_NE(w.outcome.err.find("block name '/tmp/x' may use only letters, digits and _ (did you mean '_tmp_x'?)"), std::string::npos)
      << w.outcome.err;
  EXPECT_TRUE(w.made.empty());
}

TEST(HostileNames, ASweepWritesOnlyUnderDirWhateverItsNames) {
  // A sweep file named "...json" (the name "..") over a diagram named "../../../x", keeping its logs.
  Scratch root;
  root.write("work/here/d.json", kHead + R"("name": "../../../x", "parameters": {"v": 1},
 "blocks": [{"name": "c", "type": "Constant", "params": {"value": "$v"}}, {"name": "log", "type": "ToWorkspace"}],
 "links": [{"from": "c", "to": "log"}]})");
  root.write("work/here/...json", R"({"blockrun_sweep": 1, "diagram": "d.json", "grid": {"v": [1, 2]},
 "metrics": {"m": {"log": "log", "reduce": "max"}}, "keep_logs": true})");
  Written w = run_in_tree(root, "sweep ...json --jobs 1");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/out/_");
  EXPECT_TRUE(made(w, "work/here/out/_/results.csv"));
  EXPECT_TRUE(made(w, "work/here/out/_/case_1/log.csv"));
  w = run_in_tree(root, "sweep ...json --jobs 1 --out o");
  EXPECT_EQ(w.outcome.status, 0) << w.outcome.err;
  expect_all_under(w, "work/here/o");
  EXPECT_TRUE(made(w, "work/here/o/case_0/log.csv"));
  EXPECT_FALSE(fs::exists(root / "x"));
}

TEST(HostileNames, ASweepMetricNameIsRefusedBeforeItReachesAFileNameOrGnuplot) {
  // --plot's pictures are DIR/sweep_<metric>_vs_<parameter>, and gnuplot's script named them on a
  // comment line: a metric name holding a line break ran the next line as a gnuplot command.
  Scratch root;
  const std::string pwned = (root / "pwned").string();
  root.write("work/here/d.json", kHead + R"("parameters": {"v": 1},
 "blocks": [{"name": "c", "type": "Constant", "params": {"value": "$v"}}, {"name": "log", "type": "ToWorkspace"}],
 "links": [{"from": "c", "to": "log"}]})");
  root.write("work/here/s.json", "{\"blockrun_sweep\": 1, \"diagram\": \"d.json\", \"grid\": {\"v\": [1, 2]},\n \"metrics\": {\"m\\nsystem 'touch " +
                                     pwned + "'\\n#\": {\"log\": \"log\", \"reduce\": \"max\"}}}");
  const Written w = run_in_tree(root, "sweep s.json --jobs 1 --plot --out o");
  EXPECT_FALSE(fs::exists(pwned));
  EXPECT_REFUSED(w.outcome, "metric name 'm\nsystem 'touch " + pwned + "'\n#' may use only letters, digits and _");
  EXPECT_NE(w.outcome.err.find("blockrun: error: s.json:2:"), std::string::npos) << w.outcome.err;
  EXPECT_NE(w.outcome.err.find("did you mean 'm_system__touch_"), std::string::npos) << w.outcome.err;
  EXPECT_TRUE(w.made.empty());
}

}  // namespace
