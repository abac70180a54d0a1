// parse_json_text reads plain JSON itself and hands anything else to nlohmann's reader: on every
// diagram of the repository and on texts made to reach each of its branches, both readers must
// build the same document, to the line and column of every value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/load/json_source.hpp"

using namespace blockrun;

namespace {

void expect_same(const std::string& text, const std::string& name) {
  SCOPED_TRACE(name);
  const auto quick = parse_json_text(text, name);
  const auto slow = parse_json_text_by_nlohmann(text, name);
  ASSERT_EQ(quick->json(), slow->json());
  EXPECT_EQ(quick->json().dump(), Json::parse(text).dump());  // and the same as nlohmann's own tree
  EXPECT_EQ(quick->json().dump(), slow->json().dump());  // the same types too (unsigned, signed, double)
  ASSERT_EQ(quick->nodes.size(), slow->nodes.size());
  for (std::uint32_t i = 0; i < quick->nodes.size(); ++i) {
    const auto &a = quick->nodes[i], &b = slow->nodes[i];
    EXPECT_EQ(a.offset, b.offset) << "node " << i;
    EXPECT_EQ(quick->position(i), slow->position(i)) << "node " << i;
    EXPECT_EQ(quick->kind(i), slow->kind(i)) << "node " << i;
    EXPECT_EQ(quick->size(i), slow->size(i)) << "node " << i;
    if (quick->nodes[i].is_container()) EXPECT_EQ(a.first(), b.first()) << "node " << i;
    EXPECT_EQ(quick->key(i), slow->key(i)) << "node " << i;
    EXPECT_EQ(quick->string(i), slow->string(i)) << "node " << i;
  }
  EXPECT_EQ(quick->children, slow->children);
  EXPECT_EQ(quick->members.size(), slow->members.size());
}

TEST(JsonReaders, SameDocumentOnEveryDiagram) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(BLOCKRUN_SOURCE_DIR)) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".json" || path.find("/build") != std::string::npos) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      parse_json_text_by_nlohmann(text.str(), path);
    } catch (const Error&) {
      continue;  // a malformed file of the tests: the refusal tests cover it
    }
    expect_same(text.str(), path);
    ++files;
  }
  EXPECT_GT(files, 50);
}

TEST(JsonReaders, SameDocumentOnEdgeCases) {
  expect_same("0", "zero");
  expect_same("  -0 ", "minus zero");
  expect_same("[1,-1,18446744073709551615,18446744073709551616,-9223372036854775808,-9223372036854775809]", "ints");
  expect_same("[0.5,-1.5e3,2E-2,1e+2,1e-400,4.9e-324]", "floats (below range: nlohmann's)");
  EXPECT_THROW(parse_json_text("[1e400]", "over"), Error);  // refused as before: json_errors_test
  expect_same("{\"a\":\n1\n,\r\n\t\"b\" : [ true ,false,null,{} ,[]],\"c\":\"x\\\"\\\\\\/\\b\\f\\n\\r\\t\"}\n", "mixed");
  expect_same("{\"u\": \"\\u00e9 \xc3\xa9\"}", "unicode: nlohmann's");
  std::string wide = "{";
  for (int i = 0; i < 40; ++i) wide += (i ? ",\"k" : "\"k") + std::to_string(i) + "\": " + std::to_string(i);
  expect_same(wide + "}", "an indexed object");
  expect_same("\xef\xbb\xbf{\"bom\": 1}", "a byte order mark: nlohmann's");
}

TEST(JsonReaders, SameDocumentOnStringsOfEveryLength) {
  // The quick reader looks for the end of a string 16 characters at a time, then one by one: an
  // escape, a quote, a DEL (plain) or a non-ASCII character (nlohmann's) at every place of
  // strings up to 40 long, as a key, a value and an element, and alone, ending the text.
  int texts = 0;
  for (std::size_t length = 0; length <= 40; ++length) {
    for (const std::string special : {"", "\\n", "\\\"", "\x7f", "\xc3\xa9"}) {
      for (std::size_t at = 0; at <= length; ++at) {
        std::string s(length, 'a');
        s.insert(at, special);
        expect_same("{\"" + s + "\": \"" + s + "\", \"n\": [\"" + s + "\", 1]}", "a string of " + std::to_string(length));
        expect_same("\"" + s + "\"", "a string alone, to the end of the text");
        texts += 2;
      }
    }
  }
  EXPECT_EQ(texts, 2 * 5 * (41 * 42 / 2));
}

}  // namespace
