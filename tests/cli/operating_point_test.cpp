// The real `blockrun` with operating points (docs/diagram-format.md#operating-points): `--save-op T
// --out DIR` writes DIR/op.json, `--op FILE` starts from it, and the restarted run's log equals the
// uninterrupted run's from T on, byte for byte; a bad op.json or T is refused (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace blockrun::test::cli;
using Scratch = blockrun::test::TempDir;
using blockrun::test::read_text;

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "expected '" << (part) << "' in:\n" << (text)

const char* const kLoop = R"({
  "blockrun": 1,
  "name": "loop",
  "simulation": {"dt": 0.1, "t_final": 2, "solver": "ode4"},
  "blocks": [
    {"name": "u", "type": "Sine", "params": {"frequency": 3}},
    {"name": "s", "type": "Sum", "params": {"signs": "+-"}},
    {"name": "d", "type": "UnitDelay", "params": {"initial": 0.25}},
    {"name": "x", "type": "Integrator", "params": {"initial": 1}},
    {"name": "log", "type": "ToWorkspace"}
  ],
  "links": [{"from": "u", "to": "s.in1"}, {"from": "d", "to": "s.in2"}, {"from": "s", "to": "x"},
            {"from": "x", "to": ["d", "log"]}]
})";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return lines;
}

TEST(OperatingPointCommand, SavedAtTAndRestartedTheLogEqualsTheUninterruptedRunsFromTOn) {
  Scratch s;
  s.write("loop.json", kLoop);
  const Outcome whole = run_blockrun_in(s.path(), "loop.json --save-op 0.7 --out whole --quiet", s.path());
  ASSERT_EQ(whole.status, 0) << whole.err;
  const std::string op = read_text(s / "whole/op.json");
  EXPECT_HAS(op, "\"t\": 0.7000000000000001");  // 7*0.1, as the run computes the grid time
  EXPECT_HAS(op, "\"x\": [");
  EXPECT_HAS(op, "\"d\": [");
  const Outcome again = run_blockrun_in(s.path(), "loop.json --op whole/op.json --out again", s.path());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_HAS(again.out, "14 of 14 steps (t = 0.7");
  const auto a = lines_of(read_text(s / "whole/log.csv")), b = lines_of(read_text(s / "again/log.csv"));
  ASSERT_EQ(a.size(), 22u);  // the header and 21 rows
  ASSERT_EQ(b.size(), 15u);
  EXPECT_EQ(b[0], a[0]);
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_EQ(b[i], a[i + 7]) << i;
}

TEST(OperatingPointCommand, WithoutOutItGoesToTheDefaultOutFolderAsTheLogsDo) {
  Scratch s;
  s.write("loop.json", kLoop);
  const Outcome r = run_blockrun_in(s.path(), "loop.json --save-op 0", s.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(s / "out/loop/op.json"));
  EXPECT_HAS(r.out, "op.json");
}

TEST(OperatingPointCommand, ATimeThatIsNoGridTimeIsRefusedNamingTheNearest) {
  Scratch s;
  s.write("loop.json", kLoop);
  const Outcome r = run_blockrun_in(s.path(), "loop.json --save-op 0.75", s.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "--save-op");
  EXPECT_HAS(r.err, "t = 0.75 is not a grid time");
  EXPECT_HAS(r.err, "0.7 and 0.8");
}

TEST(OperatingPointCommand, AnOpJsonWithAnUnknownBlockOrAWrongSizeIsRefusedWithFileAndLine) {
  Scratch s;
  s.write("loop.json", kLoop);
  s.write("unknown.json", "{\"blockrun_op\": 1, \"t\": 0.5,\n  \"states\": {\n    \"xx\": [1]}}");
  const Outcome u = run_blockrun_in(s.path(), "loop.json --op unknown.json", s.path());
  EXPECT_EQ(u.status, 2);
  EXPECT_HAS(u.err, "unknown.json:3:");
  EXPECT_HAS(u.err, "no block 'xx'");
  EXPECT_HAS(u.err, "'x'");
  s.write("size.json", "{\"blockrun_op\": 1, \"t\": 0.5,\n  \"states\": {\"d\": [1],\n    \"x\": [1, 2]}}");
  const Outcome w = run_blockrun_in(s.path(), "loop.json --op size.json", s.path());
  EXPECT_EQ(w.status, 2);
  EXPECT_HAS(w.err, "size.json:3:");
  EXPECT_HAS(w.err, "has 2 values, but the block's is 1");
  EXPECT_EQ(w.err.find("std::"), std::string::npos);
}

}  // namespace
