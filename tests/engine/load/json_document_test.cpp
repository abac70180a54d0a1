// A parsed document holds its values itself (engine/load/json_source.hpp): kinds, scalars,
// strings and keys read in place, a part made nlohmann JSON on demand, and each value's line and
// column worked out from its offset. Checked against nlohmann's own parse of the same text and
// against positions counted by hand.
#include <gtest/gtest.h>

#include <string>

#include "blocks/library.hpp"
#include "engine/load/diagram.hpp"
#include "engine/load/json_source.hpp"

using namespace blockrun;

namespace {

TEST(JsonDocument, ValuesAreReadWhereTheyAreWritten) {
  const std::string text = R"({"s": "plain", "e": "tab\there \"q\"", "n": [1, -2, 2.5, true, null], "o": {"k": {}}})";
  const auto doc = parse_json_text(text, "t.json");
  ASSERT_EQ(doc->kind(0), JsonKind::Object);
  ASSERT_EQ(doc->size(0), 4u);
  const std::uint32_t s = doc->element(0, 0), e = doc->element(0, 1), n = doc->element(0, 2), o = doc->element(0, 3);
  EXPECT_EQ(doc->key(s), "s");
  EXPECT_EQ(doc->string(s), "plain");
  EXPECT_EQ(doc->string(e), "tab\there \"q\"");  // unescaped, appended after the text in the pool
  EXPECT_EQ(doc->key(o), "o");
  ASSERT_EQ(doc->size(n), 5u);
  EXPECT_EQ(doc->kind(doc->element(n, 0)), JsonKind::Unsigned);
  EXPECT_EQ(doc->nodes[doc->element(n, 0)].unsigned_integer(), 1u);
  EXPECT_EQ(doc->kind(doc->element(n, 1)), JsonKind::Integer);
  EXPECT_EQ(doc->nodes[doc->element(n, 1)].integer(), -2);
  EXPECT_EQ(doc->kind(doc->element(n, 2)), JsonKind::Float);
  EXPECT_EQ(doc->nodes[doc->element(n, 2)].number(), 2.5);
  EXPECT_EQ(doc->kind(doc->element(n, 3)), JsonKind::Boolean);
  EXPECT_EQ(doc->kind(doc->element(n, 4)), JsonKind::Null);
  EXPECT_EQ(doc->string(n), "");                      // not a string
  EXPECT_EQ(doc->element(n, 5), JsonDocument::kNoNode);  // past the end
  EXPECT_EQ(doc->element(s, 0), JsonDocument::kNoNode);  // a scalar has no children

  // Made JSON: the whole, a part, and a part with members left out, as nlohmann reads them.
  EXPECT_EQ(doc->json().dump(), Json::parse(text).dump());
  EXPECT_EQ(doc->json(n).dump(), "[1,-2,2.5,true,null]");
  EXPECT_EQ(doc->json_without(0, {"e", "n"}).dump(), R"({"s":"plain","o":{"k":{}}})");
  EXPECT_TRUE(doc->json(JsonDocument::kNoNode).is_null());
}

TEST(JsonDocument, LinesAndColumnsComeFromTheOffsets) {
  // Line 1 `{`, line 2 ` "a": [1,` (CR LF ends lines 1 and 2: the CR is a character of its
  // line), line 3 empty, line 4 `  2]}`.
  const auto doc = parse_json_text("{\r\n \"a\": [1,\r\n\n  2]}", "t.json");
  const std::uint32_t a = doc->element(0, 0);
  EXPECT_EQ(doc->position(0), std::make_pair(1, 2));  // just past the brace, where the reader stood
  EXPECT_EQ(doc->position(a), std::make_pair(2, 5));  // a member: just past its key, at the colon
  EXPECT_EQ(doc->position(doc->element(a, 0)), std::make_pair(2, 10));  // just past the 1 and the comma it ended at
  EXPECT_EQ(doc->position(doc->element(a, 1)), std::make_pair(4, 5));
  EXPECT_EQ(doc->where_of(doc->element(a, 1)).line, 4);
  EXPECT_EQ(doc->where_of(doc->element(a, 1)).file, "t.json");
  ASSERT_EQ(doc->line_starts.size(), 4u);
  EXPECT_EQ(doc->line_starts[3], 15u);
}

TEST(JsonDocument, ASubsystemsInlineDiagramIsReadInPlaceAndNotCopiedIntoItsParams) {
  const std::string text = R"({
    "blockrun": 1, "simulation": {"dt": 0.1, "t_final": 1},
    "parameters": {"K": 2, "G": 3},
    "blocks": [{"name": "sub", "type": "Subsystem", "params": {
      "parameters": {"k": "$K"},
      "diagram": {"parameters": {"k": 1},
                  "blocks": [{"name": "u", "type": "Inport"},
                             {"name": "m", "type": "Gain", "params": {"gain": "$G * $k"}},
                             {"name": "y", "type": "Outport"}],
                  "links": [{"from": "u", "to": "m"}, {"from": "m", "to": "y"}]}}}]})";
  const Registry registry = standard_registry();
  const auto model = load_diagram_text(text, "d.json", registry);
  ASSERT_EQ(model->blocks.size(), 1u);
  const DiagramBlock& sub = model->blocks[0];
  EXPECT_EQ(sub.params.dump(), R"({"parameters":{"k":"$K"}})");
  ASSERT_TRUE(sub.subsystem);
  ASSERT_EQ(sub.subsystem->blocks.size(), 3u);
  // A Gain's params stay in the document, read where they are: as JSON through params_of.
  const DiagramBlock& gain = sub.subsystem->blocks[1];
  EXPECT_TRUE(gain.params.is_null());
  EXPECT_NE(gain.params_node, JsonDocument::kNoNode);
  EXPECT_EQ(sub.subsystem->params_of(gain).dump(), R"({"gain":"$G * $k"})");
  EXPECT_EQ(sub.subsystem->links.size(), 2u);
  // The names its values depend on include those its diagram writes.
  EXPECT_EQ(sub.names_used, (std::vector<std::string>{"K", "G", "k"}));
}

}  // namespace
