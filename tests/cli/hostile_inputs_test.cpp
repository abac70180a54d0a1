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
#include <sstream>
#include <string>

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

}  // namespace
