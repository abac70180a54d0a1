// engine/io/csv: the one CSV reader and writer, on hand-written texts: each field's text, line and
// character column; RFC 4180 quotes; LF, CR LF and lone CR; ragged rows and empty fields as they
// are (the callers refuse them); the reader's own refusals at the line and column; numbers; the
// writer's quoting and 17-digit numbers read back.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/io/csv.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;

namespace {

// Every record of `text`, as the reader gives them.
std::vector<CsvRecord> records(const std::string& text) { return CsvReader(text, Where::in_file("t.csv")).records(); }

std::vector<std::vector<std::string>> texts(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  for (const CsvRecord& r : records(text)) out.push_back(r.texts());
  return out;
}

using Rows = std::vector<std::vector<std::string>>;

// The reader's refusal of `text` (a test failure if it takes it).
Error refusal(const std::string& text) {
  try {
    records(text);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return Error("accepted");
}

TEST(CsvReader, FieldsWithTheirLinesAndColumns) {
  const std::vector<CsvRecord> r = records("t,x,yy\n0,1.5,-2\n");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].line, 1);
  EXPECT_EQ(r[1].line, 2);
  EXPECT_EQ(r[1].texts(), (std::vector<std::string>{"0", "1.5", "-2"}));
  EXPECT_EQ(r[1].fields[0].column, 1);
  EXPECT_EQ(r[1].fields[1].column, 3);
  EXPECT_EQ(r[1].fields[2].column, 7);
  EXPECT_EQ(r[1].fields[2].line, 2);
}

TEST(CsvReader, BlanksAroundAnUnquotedFieldAreDroppedAndTheColumnIsItsFirstCharacter) {
  const std::vector<CsvRecord> r = records("time, x ,\ty\n");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].texts(), (std::vector<std::string>{"time", "x", "y"}));
  EXPECT_EQ(r[0].fields[1].column, 7);
  EXPECT_EQ(r[0].fields[2].column, 11);  // after the tab
}

TEST(CsvReader, QuotedFieldsHoldCommasQuotesAndLineBreaks) {
  const std::vector<CsvRecord> r = records("a,\"b, c\",\"say \"\"hi\"\"\",\" kept \"\n\"two\nlines\",x\r\nlast,\"\"\n");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].texts(), (std::vector<std::string>{"a", "b, c", "say \"hi\"", " kept "}));
  EXPECT_EQ(r[1].texts(), (std::vector<std::string>{"two\nlines", "x"}));
  EXPECT_EQ(r[1].line, 2);
  EXPECT_EQ(r[1].fields[1].line, 3);  // after the quoted line break
  EXPECT_EQ(r[1].fields[1].column, 8);
  EXPECT_EQ(r[2].line, 4);
  EXPECT_EQ(r[2].texts(), (std::vector<std::string>{"last", ""}));
}

TEST(CsvReader, BlanksAroundAQuotedFieldAreNotPartOfIt) {
  const std::vector<CsvRecord> r = records("x,  \"a b\"  ,y\n");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].texts(), (std::vector<std::string>{"x", "a b", "y"}));
  EXPECT_EQ(r[0].fields[1].column, 5);  // the opening quote
}

TEST(CsvReader, LinesEndInLfCrLfOrALoneCr) {
  const Rows expected = {{"t", "x"}, {"0", "1"}, {"1", "2"}};
  EXPECT_EQ(texts("t,x\n0,1\n1,2\n"), expected);
  EXPECT_EQ(texts("t,x\r\n0,1\r\n1,2\r\n"), expected);
  EXPECT_EQ(texts("t,x\r0,1\r1,2"), expected);
  EXPECT_EQ(records("t,x\r\n0,1\r\n1,2")[2].line, 3);
  EXPECT_EQ(records("t,x\r0,1\r1,2")[2].line, 3);
}

TEST(CsvReader, BlankLinesAreSkippedAndStillCounted) {
  const std::vector<CsvRecord> r = records("\n  \nt,x\n\n\t\n0,1\n\n");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].line, 3);
  EXPECT_EQ(r[1].line, 6);
  EXPECT_TRUE(records("").empty());
  EXPECT_TRUE(records("\n \r\n").empty());
}

TEST(CsvReader, RaggedRowsAndEmptyFieldsComeAsTheyAre) {
  const std::vector<CsvRecord> r = records("t,x,y\n0,1\n1,2,3,4\n,,\n5,\n");
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[1].fields.size(), 2u);
  EXPECT_EQ(r[2].fields.size(), 4u);
  EXPECT_EQ(r[3].texts(), (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(r[3].fields[2].column, 3);
  EXPECT_EQ(r[4].texts(), (std::vector<std::string>{"5", ""}));
  EXPECT_EQ(r[4].fields[1].column, 3);
}

TEST(CsvReader, ARecordReadIntoTheSameStorageLosesTheLongerRowsFields) {
  CsvReader reader("a,b,c\nd\n", {});
  CsvRecord record;
  ASSERT_TRUE(reader.next(record));
  EXPECT_EQ(record.fields.size(), 3u);
  ASSERT_TRUE(reader.next(record));
  EXPECT_EQ(record.texts(), (std::vector<std::string>{"d"}));
  EXPECT_FALSE(reader.next(record));
}

TEST(CsvReader, AByteOrderMarkIsSkipped) {
  const std::vector<CsvRecord> r = records("\xEF\xBB\xBFt,x\n0,1\n");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].texts(), (std::vector<std::string>{"t", "x"}));
  EXPECT_EQ(r[0].fields[0].column, 1);
}

TEST(CsvReader, ColumnsCountCharactersNotBytes) {
  const std::vector<CsvRecord> r = records("\xC3\xA9t\xC3\xA9,x\n");  // "été,x"
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].fields[1].column, 5);
}

TEST(CsvReader, AQuoteInTheMiddleOfAFieldIsRefusedWhereItIs) {
  const Error e = refusal("t,x\n0,1\"5\n");
  EXPECT_EQ(e.message(), "a quote in the middle of a field");
  EXPECT_EQ(e.where().file, "t.csv");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().column, 4);
  EXPECT_NE(e.hint().find("RFC 4180"), std::string::npos);
}

TEST(CsvReader, AQuoteNeverClosedIsRefusedAtItsOpeningQuote) {
  const Error e = refusal("t,x\n0,\"never\nclosed\n");
  EXPECT_EQ(e.message(), "a quoted field is never closed");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().column, 3);
}

TEST(CsvReader, TextAfterAClosingQuoteIsRefused) {
  const Error e = refusal("a,\"b\" c\n");
  EXPECT_EQ(e.message(), "text after a quoted field's closing quote");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().column, 7);
}

TEST(CsvReader, RefusalsAndWhereKeepTheCallersBlock) {
  Where base = Where::in_file("data.csv");
  base.block = "xd";
  base.type = "FromWorkspace";
  try {
    CsvReader(std::string("a,b\"\n"), base).records();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().block, "xd");
    EXPECT_EQ(e.where().type, "FromWorkspace");
    EXPECT_EQ(e.where().column, 4);
  }
  const Where w = CsvReader(std::string(), base).where(7, 2);
  EXPECT_EQ(w.file, "data.csv");
  EXPECT_EQ(w.line, 7);
  EXPECT_EQ(w.column, 2);
  EXPECT_EQ(w.block, "xd");
}

TEST(CsvReader, ANumberIsRefusedAtItsFieldsColumn) {
  CsvReader reader("t,x,y\n0, 1, 2.5m\n", Where::in_file("d.csv"));
  CsvRecord record;
  ASSERT_TRUE(reader.next(record));
  ASSERT_TRUE(reader.next(record));
  double v = 0;
  EXPECT_EQ(parse_csv_number(record.fields[1].text, v), CsvNumber::Ok);
  const CsvField& bad = record.fields[2];
  EXPECT_EQ(parse_csv_number(bad.text, v), CsvNumber::NotANumber);
  EXPECT_EQ(reader.where(bad.line, bad.column).str(), "d.csv:2:7: ");
}

TEST(CsvNumbers, WhatAFieldHolds) {
  double v = 0;
  EXPECT_EQ(parse_csv_number("1.5", v), CsvNumber::Ok);
  EXPECT_EQ(v, 1.5);
  EXPECT_EQ(parse_csv_number("+7", v), CsvNumber::Ok);
  EXPECT_EQ(v, 7);
  EXPECT_EQ(parse_csv_number("-1e-3", v), CsvNumber::Ok);
  EXPECT_EQ(v, -1e-3);
  EXPECT_EQ(parse_csv_number("0.10000000000000001", v), CsvNumber::Ok);
  EXPECT_EQ(v, 0.1);
  EXPECT_EQ(parse_csv_number("", v), CsvNumber::Empty);
  for (const char* text : {"abc", "2.5m", "1 2", "+", "+-1", "++1", "1e999", "0x10", "1,5"})
    EXPECT_EQ(parse_csv_number(text, v), CsvNumber::NotANumber) << text;
  for (const char* text : {"nan", "NaN", "-nan", "inf", "-inf", "+inf", "infinity"})
    EXPECT_EQ(parse_csv_number(text, v), CsvNumber::NotFinite) << text;
  EXPECT_EQ(parse_csv_number("-inf", v), CsvNumber::NotFinite);
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
}

TEST(CsvWriter, AFieldIsQuotedOnlyWhenItMustBe) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("in side"), "in side");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("x\ny"), "\"x\ny\"");
  EXPECT_EQ(csv_field("x\ry"), "\"x\ry\"");
  EXPECT_EQ(csv_field(" lead"), "\" lead\"");
  EXPECT_EQ(csv_field("trail\t"), "\"trail\t\"");
  EXPECT_EQ(csv_line({"t", "a,b", ""}), "t,\"a,b\",\n");
}

TEST(CsvWriter, WhatItWritesReadsBackTheSame) {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "", "x\ny", " blank ", "\"", "x\r\ny"};
  const std::string text = csv_line(fields) + csv_line({"second"});
  const std::vector<CsvRecord> r = records(text);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].texts(), fields);
  EXPECT_EQ(r[1].texts(), (std::vector<std::string>{"second"}));
  EXPECT_EQ(split_csv_line(csv_line(fields)), fields);
  EXPECT_EQ(split_csv_line(""), (std::vector<std::string>{""}));
}

TEST(CsvWriter, NumbersHave17SignificantDigitsAndReadBackAsTheSameDouble) {
  EXPECT_EQ(csv_number(0.1), "0.10000000000000001");
  EXPECT_EQ(csv_number(1), "1");
  EXPECT_EQ(csv_number(-1.0 / 3), "-0.33333333333333331");
  EXPECT_EQ(csv_number(2.5e-300), "2.5e-300");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(csv_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(csv_number(std::nan("")), "nan");
  EXPECT_EQ(csv_number(-std::nan("")), "nan");  // whatever its sign bit
  EXPECT_EQ(csv_number(-2.2250738585072014e-308).size(), static_cast<std::size_t>(kCsvNumberChars));  // the longest
  std::mt19937_64 random(7);
  for (int k = 0; k < 10000; ++k) {
    double x = 0;
    const std::uint64_t bits = random();
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = csv_number(x);
    EXPECT_LE(text.size(), static_cast<std::size_t>(kCsvNumberChars)) << text;
    double back = 0;
    ASSERT_EQ(parse_csv_number(text, back), CsvNumber::Ok) << text;
    EXPECT_EQ(back, x) << text;
  }
}

// The text printf's "%.17g" gives, through std::to_chars (the standard says they are the same).
std::string printf_17g(double x) {
  char text[64];
  return std::string(text, std::to_chars(text, text + sizeof text, x, std::chars_format::general, 17).ptr);
}

TEST(CsvWriter, NumbersAreWrittenByteForByteAsPrintfWrites17g) {
  std::vector<double> values = {0.0, -0.0, 1, -1, 0.1, 0.3, 1.0 / 3, 2.0 / 3, 5e-324, 1e-323,
                                std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                1234567890123456.25, 1234567890123456.75, -1234567890123456.25,  // ties: half to even
                                9007199254740993.0, 99999999999999999.0, 9.9999999999999999e22, 1e16, 1e17, 1e-5,
                                1.0001e-4, 9.99999999999999e-5, 123456789012345678.0};
  for (int e = -325; e <= 308; ++e) {  // around every power of ten, and its multiples
    const double p = std::pow(10.0, e);
    for (int d = 1; d <= 9; ++d)
      for (double x : {d * p, std::nextafter(d * p, 0.0), std::nextafter(d * p, 1e308)}) values.push_back(x);
  }
  for (int k = 1; k < 20000; ++k)
    for (double x : {k * 0.001, k * 0.1, k * 0.25, k / 1024.0, 1e15 + k * 0.125, k * 1e-5, -k * 0.5}) values.push_back(x);
  for (int k = 0; k < 1100; ++k) values.push_back(std::ldexp(1.0, -1074 + k));  // subnormals and above
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 100000; ++k) {
    double x = 0;
    const std::uint64_t bits = random();
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isnan(x)) values.push_back(x);
    values.push_back(normal(random) * std::pow(10.0, static_cast<int>(random() % 40) - 20));
  }
  int different = 0;
  for (double x : values) {
    char text[kCsvNumberRoom];
    const std::string written(text, write_csv_number(text, x));
    if (written != printf_17g(x) && ++different <= 10) ADD_FAILURE() << written << " for " << printf_17g(x);
  }
  EXPECT_EQ(different, 0) << "of " << values.size();
}

// Each record as "line: line:column:text | ...", to compare readings.
std::string described(const std::vector<CsvRecord>& records) {
  std::string out;
  for (const CsvRecord& r : records) {
    out += std::to_string(r.line) + ":";
    for (const CsvField& f : r.fields) out += " " + std::to_string(f.line) + ":" + std::to_string(f.column) + ":" + f.text + " |";
    out += "\n";
  }
  return out;
}

TEST(CsvFileReader, ReadsTheSameRecordsWhereverItsChunksEnd) {
  const blockrun::test::TempDir dir;
  const std::string text =
      "\xEF\xBB\xBFt, \"x, y\" ,z\r\n\r\n0,\"two\r\nlines\",\"say \"\"hi\"\"\"\r\n1,\xC3\xA9,\n\n2\r3,4,5,6\n  \n7,8,9";
  const std::string expected = described(records(text));
  ASSERT_EQ(expected.substr(0, 22), "1: 1:1:t | 1:4:x, y | ");  // the byte order mark is no character
  const auto path = dir.write("a.csv", text);
  for (std::size_t chunk = 1; chunk <= text.size() + 1; ++chunk) {
    std::optional<CsvReader> reader = CsvReader::open(path, Where::in_file("t.csv"), chunk);
    ASSERT_TRUE(reader);
    EXPECT_EQ(described(reader->records()), expected) << "chunks of " << chunk << " bytes";
  }
  EXPECT_EQ(described(CsvReader::open(path, {})->records()), expected);  // the default chunk
}

TEST(CsvFileReader, RefusesAtTheSamePlaceWhereverItsChunksEnd) {
  const blockrun::test::TempDir dir;
  const auto path = dir.write("a.csv", "t,x\n0,1\n1,\"never\nclosed\n");
  for (std::size_t chunk : {1, 2, 5, 13, 1 << 20}) {
    try {
      CsvReader::open(path, Where::in_file("a.csv"), chunk)->records();
      ADD_FAILURE() << "accepted, chunks of " << chunk;
    } catch (const Error& e) {
      EXPECT_EQ(e.message(), "a quoted field is never closed");
      EXPECT_EQ(e.where().str(), "a.csv:3:3: ") << "chunks of " << chunk;
    }
  }
}

TEST(CsvFileReader, AFileThatCannotBeOpenedIsNothing) {
  const blockrun::test::TempDir dir;
  EXPECT_FALSE(CsvReader::open(dir / "missing.csv", {}));
  EXPECT_FALSE(CsvReader::open(dir.path(), {}));  // a folder
}

}  // namespace
