// Where a malformed diagram is refused: the line and column of the offending token's first
// character (worked out by hand on each text below), not the end of what the parser read.
#include <gtest/gtest.h>

#include <string>

#include "blocks/library.hpp"
#include "engine/error.hpp"
#include "engine/load/diagram.hpp"

using namespace blockrun;

namespace {
Where refusal(const std::string& text, std::string* what = nullptr) {
  static const Registry registry = standard_registry();
  try {
    load_diagram_text(text, "bad.json", registry);
  } catch (const Error& e) {
    if (what) *what = e.what();
    return e.where();
  }
  ADD_FAILURE() << "not refused:\n" << text;
  return {};
}
void expect_at(const std::string& text, int line, int column, const std::string& words) {
  std::string what;
  const Where w = refusal(text, &what);
  EXPECT_EQ(w.file, "bad.json") << what;
  EXPECT_EQ(w.line, line) << what;
  EXPECT_EQ(w.column, column) << what;
  EXPECT_NE(what.find(words), std::string::npos) << what;
}
}  // namespace

TEST(JsonErrors, ABadLiteralIsPointedAtItsFirstLetter) {
  // line 3: `  "name": tru,`: "tru" starts at column 11.
  expect_at("{\n  \"blockrun\": 1,\n  \"name\": tru,\n  \"blocks\": []\n}\n", 3, 11, "invalid literal");
}

TEST(JsonErrors, AnUnexpectedStringIsPointedAtItsOpeningQuote) {
  // a missing comma: `{"blockrun": 1 "name": "x"}`, the quote of "name" at column 16.
  expect_at(R"({"blockrun": 1 "name": "x"})", 1, 16, "unexpected string literal");
  // ... also after a string with an escaped quote: `"a\"b"` ends at column 30, "x" opens at 32.
  expect_at(R"({"blockrun": 1, "name": "a\"b" "x": 1})", 1, 32, "unexpected string literal");
}

TEST(JsonErrors, AStructuralCharacterIsPointedAtItself) {
  // a trailing comma: line 2 `  "blockrun": 1, }`, the brace at column 18.
  expect_at("{\n  \"blockrun\": 1, }\n", 2, 18, "unexpected '}'");
}

TEST(JsonErrors, AnOverflowingNumberIsPointedAtItsFirstDigit) {
  expect_at(R"({"blockrun": 1, "x": 1e999})", 1, 22, "not finite");
}

TEST(JsonErrors, TheEndOfInputIsJustPastTheLastCharacter) {
  expect_at("{\"blockrun\": 1", 1, 15, "unexpected end of input");
}

TEST(JsonErrors, ALineBreakInsideAStringIsPointedAtItself) {
  // `{"name": "x` then a raw line break: the break is character 12 of line 1.
  expect_at("{\"name\": \"x\ny\"}", 1, 12, "invalid string");
}
