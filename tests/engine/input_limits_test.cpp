// The bounds that keep a hostile input's cost close to its size: the JSON reader's
// nesting limit, its position table, "did you mean" over long names, and the $NAME scanners that
// replaced std::regex (which recursed once per character).
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "engine/error.hpp"
#include "engine/expression.hpp"
#include "engine/load/json_source.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/parameter_scope.hpp"

using namespace blockrun;

namespace {

std::string nested(int depth) { return std::string(depth, '[') + "1" + std::string(depth, ']'); }

Error refusal_of(const std::string& text) {
  try {
    parse_json_text(text, "t.json");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 200);
  return Error("");
}

}  // namespace

TEST(JsonDepth, TwoHundredFiftySixLevelsAreReadAndOneMoreIsRefusedAtItsBracket) {
  ASSERT_EQ(kMaxJsonDepth, 256);
  const auto doc = parse_json_text(nested(256), "t.json");
  const Json root = doc->json();
  const Json* v = &root;
  for (int i = 0; i < 256; ++i) v = &(*v)[0];
  EXPECT_EQ(*v, 1);
  // On line 2, `{"x": ` (6 characters, its '{' level 1), then the k-th '[' opens level k + 1 at
  // column 6 + k: level 257 at column 262.
  const Error e = refusal_of("\n{\"x\": " + nested(300) + "}");
  EXPECT_EQ(e.where().file, "t.json");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().column, 6 + 256);
  EXPECT_NE(e.message().find("nested more than 256 deep"), std::string::npos) << e.what();
  // Objects count as levels too.
  std::string objects;
  for (int i = 0; i < 257; ++i) objects += "{\"a\":";
  objects += "1" + std::string(257, '}');
  EXPECT_EQ(refusal_of(objects).where().column, 5 * 256 + 1);
}

TEST(JsonPositions, EveryValueIsFoundByItsPointer) {
  // Keys with '/' and '~' (escaped ~1 and ~0 in a pointer), arrays, and a missing tail that falls
  // back to its nearest ancestor.
  const auto doc = parse_json_text("{\n \"a/b\": {\n  \"c~d\": [10,\n   [20, 30]]},\n \"e\": 1}", "t.json");
  EXPECT_EQ(doc->where("").line, 1);
  EXPECT_EQ(doc->where("/a~1b").line, 2);
  EXPECT_EQ(doc->where("/a~1b/c~0d").line, 3);
  EXPECT_EQ(doc->where("/a~1b/c~0d/1").line, 4);
  EXPECT_EQ(doc->where("/a~1b/c~0d/1/1").line, 4);
  EXPECT_EQ(doc->where("/e").line, 5);
  EXPECT_EQ(doc->where("/a~1b/c~0d/7").line, 3);   // no element 7: the array
  EXPECT_EQ(doc->where("/a~1b/nothing/x").line, 2);  // no key: the object
  EXPECT_EQ(doc->where("/a~1b/c~0d/x").line, 3);    // not an index
  EXPECT_EQ(doc->where("/a~1b/c~0d/1").file, "t.json");
  // Members keep their order and duplicates are still refused, at the second one.
  EXPECT_EQ(doc->json().begin().key(), "a/b");
  const Error e = refusal_of("{\"k\": 1,\n \"j\": 2,\n \"k\": 3}");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(e.message().find("duplicate key 'k'"), std::string::npos) << e.what();
}

TEST(DidYouMean, NamesLongerThanSixtyFourLettersAreNotCompared) {
  // The edit distance is quadratic in the lengths: a 64-letter name with a typo is still
  // suggested, a 65-letter one is not (its candidates are listed instead).
  const std::string n64(64, 'k'), n65(65, 'k');
  EXPECT_EQ(nearest(n64.substr(0, 63) + "x", {"other", n64}), n64);
  EXPECT_EQ(nearest(n65.substr(0, 64) + "x", {"other", n65}), "");
  EXPECT_EQ(did_you_mean(std::string(100000, 'k'), {"gain"}), "expected one of: gain");
  // A short word is not compared with a long candidate either, and the near one still wins.
  EXPECT_EQ(nearest("gian", {std::string(100000, 'g'), "gain"}), "gain");
}

TEST(NameScanners, AMillionLetterReferenceIsAReference) {
  const std::string name(1000000, 'q');
  std::string found;
  EXPECT_TRUE(is_reference(Json("$" + name), &found));
  EXPECT_EQ(found, name);
  EXPECT_FALSE(is_reference(Json("$" + name + "-")));
  EXPECT_FALSE(is_reference(Json("$9a")));
  EXPECT_FALSE(is_reference(Json("$")));
  EXPECT_TRUE(is_reference(Json("$_a9")));
  // An unknown $NAME of a million letters is refused, with the names it could have been.
  try {
    evaluate_expression("2*$" + name);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("unknown parameter '$qqq"), std::string::npos);
  }
}

TEST(NameScanners, InfIsAWordOfItsOwn) {
  EXPECT_EQ(evaluate_expression("-inf", empty_scope(), true), -std::numeric_limits<double>::infinity());
  try {
    evaluate_expression("1/0");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("divides by zero"), std::string::npos) << e.what();
  }
}

TEST(NameScanners, AMillionLetterBlockNameIsAName) {
  const Registry registry = standard_registry();
  const std::string name(1000000, 'b');
  const auto model = load_diagram_text(R"({"blockrun": 1, "simulation": {"dt": 0.1, "t_final": 0},
      "blocks": [{"name": ")" + name + R"(", "type": "Constant", "params": {"value": 1}}]})",
                                       "t.json", registry);
  ASSERT_EQ(model->blocks.size(), 1u);
  EXPECT_EQ(model->blocks[0].name.size(), name.size());
}
