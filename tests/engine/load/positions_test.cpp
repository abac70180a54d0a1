// Where refusals point once the loader and the compiler find positions by document node rather
// than by JSON pointer (building and walking a pointer per block and per link end was a
// fifth of loading 100,000 blocks). The places are the ones the pointers gave, counted by hand on
// the text below: a member of an object (a key in a block, a parameter, a link's "to") just past
// its key, at the colon; an element of an array (one of several link ends) just past its value,
// where the reader stood.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "engine/error.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"

using namespace blockrun;

namespace positions_test {

// Line numbers on the left are the text's own (the raw string starts on line 1).
const std::string kDiagram = R"({
  "blockrun": 1,
  "simulation": {"dt": 0.1, "t_final": 1},
  "blocks": [
    {"name": "src", "type": "Constant", "params": {"value": 1}},
    {"name": "g", "type": "Gain", "params": {"gain": 2}},
    {"name": "sub", "type": "Subsystem", "params": {"diagram": {
      "blocks": [
        {"name": "u", "type": "Inport"},
        {"name": "m", "type": "Gain", "params": {"gain": 3}},
        {"name": "y", "type": "Outport"}],
      "links": [{"from": "u", "to": "m"},
                {"from": "m", "to": "y"}]}}},
    {"name": "sum", "type": "Sum", "params": {"signs": "+-"}},
    {"name": "out", "type": "ToWorkspace"}
  ],
  "links": [
    {"from": "src", "to": ["g", "sum.in2"]},
    {"from": "g", "to": "sub"},
    {"from": "sub", "to": "sum.in1"},
    {"from": "sum", "to": "out"}
  ]
})";

// kDiagram with the first occurrence of `from` replaced by `to`.
std::string text_with(const std::string& from, const std::string& to) {
  std::string text = kDiagram;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const Registry& positions_registry() {
  static const Registry r = standard_registry();
  return r;
}

Error place_refusal(const std::string& text) {
  try {
    const auto model = load_diagram_text(text, "d.json", positions_registry());
    compile(*model, positions_registry());
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "not refused";
  return Error("");
}

void expect_place(const Error& e, int line, int column) {
  EXPECT_EQ(e.where().file, "d.json") << e.what();
  EXPECT_EQ(e.where().line, line) << e.what();
  EXPECT_EQ(e.where().column, column) << e.what();
}

}  // namespace positions_test

using namespace positions_test;

TEST(Positions, TheDiagramCompiles) {
  const auto model = load_diagram_text(kDiagram, "d.json", positions_registry());
  EXPECT_EQ(compile(*model, positions_registry()).blocks().size(), 5u);
}

TEST(Positions, AnUnknownKeyInABlockIsPointedAtItsValue) {
  // line 6: `    {"name": "g", "type": "Gain", "params": {"gain": 2}, "colour": 1},`: "colour" is
  // columns 58 to 65
  const Error e = place_refusal(text_with(R"("gain": 2}})", R"("gain": 2}, "colour": 1})"));
  expect_place(e, 6, 66);
  EXPECT_EQ(e.where().block, "g");
  EXPECT_NE(std::string(e.what()).find("unknown key 'colour' in a block"), std::string::npos) << e.what();
}

TEST(Positions, ADuplicateNameIsPointedAtTheSecondNameAndSaysTheFirstLine) {
  const Error e = place_refusal(text_with(R"("name": "sum")", R"("name": "g")"));
  expect_place(e, 14, 12);  // `    {"name": "g", ...`: the key "name" is columns 6 to 11
  EXPECT_NE(std::string(e.what()).find("also at line 6"), std::string::npos) << e.what();
}

TEST(Positions, AnUnknownBlockInALinkIsPointedAtThatEnd) {
  // line 18: `    {"from": "src", "to": ["g", "summ.in2"]},`: the second end is columns 33 to 42
  const Error e = place_refusal(text_with(R"("sum.in2")", R"("summ.in2")"));
  expect_place(e, 18, 43);
  EXPECT_NE(std::string(e.what()).find("did you mean 'sum'?"), std::string::npos) << e.what();
}

// The loader takes a member's node by its place among the object's members: whatever order
// they are written in.
TEST(Positions, ALinkEndWrittenAfterTheOtherIsPointedAtItself) {
  // line 19: `    {"to": "sub", "from": "gg"},`: the key "from" is columns 19 to 24
  const Error e = place_refusal(text_with(R"({"from": "g", "to": "sub"})", R"({"to": "sub", "from": "gg"})"));
  expect_place(e, 19, 25);
  EXPECT_NE(std::string(e.what()).find("link names an unknown block 'gg'"), std::string::npos) << e.what();
}

TEST(Positions, ABadBlockNameWrittenAfterTheTypeIsPointedAtTheName) {
  // line 6: `    {"type": "Gain", "name": "g-x", ...`: the key "name" is columns 22 to 27
  const Error e = place_refusal(text_with(R"({"name": "g", "type": "Gain")", R"({"type": "Gain", "name": "g-x")"));
  expect_place(e, 6, 28);
  EXPECT_NE(std::string(e.what()).find("block name 'g-x' may use only letters, digits and _"), std::string::npos)
      << e.what();
}

TEST(Positions, ALinkKeepsItsEndsInTheOrderWritten) {
  const auto model = load_diagram_text(
      text_with(R"(["g", "sum.in2"])", R"(["g", "sum.in2", "out"])"), "d.json", positions_registry());
  ASSERT_EQ(model->links.size(), 4u);
  std::vector<std::string> ends;
  for (const PortRef& end : model->links[0].to) ends.emplace_back(end.text);
  EXPECT_EQ(ends, (std::vector<std::string>{"g", "sum.in2", "out"}));
  EXPECT_EQ(model->links[0].to[1].block(), "sum");
  EXPECT_EQ(model->links[0].to[1].port(), "in2");
  ASSERT_EQ(model->links[1].to.size(), 1u);
  EXPECT_EQ(model->links[1].to[0].text, "sub");
  EXPECT_EQ(model->links[1].to[0].block_index, 2u);
}

TEST(Positions, AnUnknownPortIsPointedAtItsLinkEndAndNamesTheBlockAndPort) {
  const Error e = place_refusal(text_with(R"("sum.in2")", R"("sum.in3")"));
  expect_place(e, 18, 42);
  EXPECT_EQ(e.where().block, "sum");
  EXPECT_EQ(e.where().type, "Sum");
  EXPECT_EQ(e.where().port, "in3");
}

TEST(Positions, AnInputWithTwoSourcesIsPointedAtTheSecondAndSaysTheFirstLine) {
  // line 20 feeds sum.in2 again, which line 18 feeds: `    {"from": "sub", "to": "sum.in2"},`,
  // its key "to" is columns 21 to 24
  const Error e = place_refusal(text_with(R"("to": "sum.in1")", R"("to": "sum.in2")"));
  expect_place(e, 20, 25);
  EXPECT_EQ(e.where().port, "in2");
  EXPECT_NE(std::string(e.what()).find("'src' (line 18)"), std::string::npos) << e.what();
}

TEST(Positions, AnUnknownParameterIsPointedAtItsValue) {
  // line 6: `    {"name": "g", "type": "Gain", "params": {"gian": 2}},`: "gian" is columns 46 to 51
  const Error e = place_refusal(text_with(R"("gain": 2)", R"("gian": 2)"));
  expect_place(e, 6, 52);
  EXPECT_EQ(e.where().block, "g");
  EXPECT_EQ(e.where().parameter, "gian");
}

TEST(Positions, ABadParameterValueIsPointedAtIt) {
  const Error e = place_refusal(text_with(R"("gain": 2)", R"("gain": "2 +")"));
  expect_place(e, 6, 52);
  EXPECT_EQ(e.where().parameter, "gain");
}

TEST(Positions, ARefusalInsideAnInlineSubsystemIsPointedInsideIt) {
  // line 12: `      "links": [{"from": "u", "to": "mm"},`: the key "to" is columns 31 to 34
  const Error link = place_refusal(text_with(R"("to": "m"})", R"("to": "mm"})"));
  expect_place(link, 12, 35);
  // line 10: `        {"name": "m", "type": "Gain", "params": {"gain": "$nope"}},`: "gain" is 50 to 55
  const Error param = place_refusal(text_with(R"("gain": 3)", R"("gain": "$nope")"));
  expect_place(param, 10, 56);
  EXPECT_EQ(param.where().block, "sub/m");
}

TEST(Positions, ABlockKeepsItsPlaceForRunTimeMessages) {
  const auto model = load_diagram_text(kDiagram, "d.json", positions_registry());
  const Program program = compile(*model, positions_registry());
  for (const ProgramBlock& b : program.blocks()) {
    EXPECT_EQ(b.where().file, "d.json");
    EXPECT_EQ(b.where().block, b.path);
    EXPECT_EQ(b.where().type, b.type);
    if (b.path == "sub/m") EXPECT_EQ(b.where().line, 10);
    if (b.path == "sum") EXPECT_EQ(b.where().line, 14);
  }
}
