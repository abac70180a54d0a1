// CSV, read and written in one place: FromWorkspace's data files (docs/diagram-format.md#41-sources),
// the logs (docs/diagram-format.md#output-files), a sweep's results.csv and timings.csv
// (docs/diagram-format.md#running-a-sweep), ArmAnimation's desired path. RFC 4180: a field in
// double quotes may hold commas, line breaks and quotes (written twice); lines end in LF or CR LF
// (or a lone CR); a UTF-8 byte order mark at the start is skipped; blank lines are skipped;
// blanks around a field are not part of it.
#pragma once

#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/error.hpp"

namespace blockrun {

// ---- Reading

struct CsvField {
  std::string text;  // unquoted, "" made ", an unquoted field's blanks around it dropped
  int line = 0;      // 1-based line of its first character (a quoted field's opening quote)
  int column = 0;    // 1-based character (not byte) column of that character
};

struct CsvRecord {
  int line = 0;  // 1-based line where the record starts
  std::vector<CsvField> fields;

  std::vector<std::string> texts() const;  // the fields' texts
};

// The records of a CSV file or text, one at a time. Refuses (Error) a quote in the middle of an
// unquoted field, text after a quoted field's closing quote and a quote never closed, at the line
// and column, with `where`'s file (and block, if any).
class CsvReader {
 public:
  // A text held whole.
  CsvReader(std::string text, Where where);
  // A file, read a chunk of `chunk_bytes` at a time (a log read back may be gigabytes: it is never
  // in memory whole); nothing when it cannot be opened (each caller says so in its own words).
  static std::optional<CsvReader> open(const std::filesystem::path& file, Where where,
                                       std::size_t chunk_bytes = std::size_t(1) << 20);

  // The next record into `record` (its storage reused: a row costs no allocation once the
  // fields' texts have grown); false at the end.
  bool next(CsvRecord& record);
  // The records not read yet.
  std::vector<CsvRecord> records();

  // `where` at a line and column, for the caller's own refusals.
  Where where(int line, int column = 0) const;

 private:
  struct NeedMore {};  // the window ends inside what is being read: read on, then read it again
  bool more();         // pos_ is in the text; at the window's end, NeedMore unless the file is done
  void read_on();
  bool read_record(CsvRecord& record);
  void read_field(CsvField& field);
  void read_quoted(CsvField& field);
  void end_line();
  bool at_line_end();
  void skip_blanks();
  Error refusal(int line, int column, std::string message, std::string hint = {}) const;

  std::string text_;  // the whole text, or the window of the file read so far and not yet passed
  Where where_;
  std::ifstream file_;
  std::size_t chunk_bytes_ = 0;
  bool done_ = true;      // nothing more to read into text_
  bool started_ = false;  // past the byte order mark, if any
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
};

// The fields of one record held in `text` (a line, or more where a quoted field holds a line
// break), undoing csv_field; one empty field for a blank text.
std::vector<std::string> split_csv_line(const std::string& text);

// What a field holds as a number: std::from_chars' general format, a leading '+' allowed (a
// spreadsheet may write one), nothing else before or after it. A number beyond a double's range is
// NotANumber; nan and inf are NotFinite, with `value` set: each reader decides whether it takes them.
enum class CsvNumber { Ok, Empty, NotANumber, NotFinite };
CsvNumber parse_csv_number(std::string_view text, double& value);

// ---- Writing

// A field: as is, or in double quotes (its quotes doubled) when it holds a comma, a quote or a line
// break, or starts or ends with a blank (which a reader drops).
std::string csv_field(std::string_view text);
// A record: the fields as csv_field writes them, joined by commas, and a line end.
std::string csv_line(const std::vector<std::string>& fields);

// The most characters write_csv_number writes ("-2.2250738585072014e-308").
inline constexpr int kCsvNumberChars = 24;
// The room write_csv_number needs at p: it copies its digits in fixed-size pieces, which may write
// (and leave) bytes beyond the number's end, where the next one goes.
inline constexpr int kCsvNumberRoom = 40;

// x as printf's "%.17g" (std::to_chars's general format with precision 17) writes it, byte for
// byte, at most kCsvNumberChars characters in kCsvNumberRoom bytes, in about a third of
// std::to_chars's instructions (~230 a number against ~700, benchmarks/README.md): the 17 digits
// from one 64 x 128-bit product with a table of powers of ten, std::to_chars itself where that
// product cannot decide the last digit (a tie, or within the table's error of one) and for inf
// and nan.
char* write_17_significant_digits(char* p, double x);

// x with 17 significant digits, so that it reads back as the same double; every NaN as "nan".
// Writes at most kCsvNumberChars characters at p and returns their end, but needs kCsvNumberRoom
// bytes there (inline: a log writes its rows with it as the run goes).
inline char* write_csv_number(char* p, double x) {
  if (x != x) {
    *p++ = 'n', *p++ = 'a', *p++ = 'n';
    return p;
  }
  return write_17_significant_digits(p, x);
}
std::string csv_number(double x);

}  // namespace blockrun
