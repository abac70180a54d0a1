#include "engine/io/csv.hpp"

#include <algorithm>
#include <cmath>

namespace blockrun {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// A byte that starts a character (not a UTF-8 continuation byte): columns count characters.
bool starts_character(char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }

}  // namespace

std::vector<std::string> CsvRecord::texts() const {
  std::vector<std::string> out;
  out.reserve(fields.size());
  for (const CsvField& f : fields) out.push_back(f.text);
  return out;
}

CsvReader::CsvReader(std::string text, Where where) : text_(std::move(text)), where_(std::move(where)) {}

std::optional<CsvReader> CsvReader::open(const std::filesystem::path& file, Where where, std::size_t chunk_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return std::nullopt;  // which an ifstream opens, then cannot read
  CsvReader reader(std::string(), std::move(where));
  reader.file_.open(file, std::ios::binary);
  if (!reader.file_) return std::nullopt;
  reader.chunk_bytes_ = std::max<std::size_t>(chunk_bytes, 1);
  reader.done_ = false;
  return reader;
}

Where CsvReader::where(int line, int column) const {
  Where w = where_;
  w.line = line;
  w.column = column;
  return w;
}

Error CsvReader::refusal(int line, int column, std::string message, std::string hint) const {
  return Error(std::move(message), where(line, column), std::move(hint));
}

bool CsvReader::more() {
  if (pos_ < text_.size()) return true;
  if (!done_) throw NeedMore{};
  return false;
}

// The window from pos_ on, and the file's next chunk after it.
void CsvReader::read_on() {
  text_.erase(0, pos_);
  pos_ = 0;
  const std::size_t kept = text_.size();
  const std::size_t chunk = std::max(chunk_bytes_, kept);  // a record longer than a chunk: doubling, not re-read chunk by chunk
  text_.resize(kept + chunk);
  file_.read(text_.data() + kept, static_cast<std::streamsize>(chunk));
  text_.resize(kept + static_cast<std::size_t>(file_.gcount()));
  if (file_.bad()) throw Error("cannot be read to its end", where_, "is it a file, and readable?");
  if (!file_) done_ = true;  // its end
}

bool CsvReader::next(CsvRecord& record) {
  while (true) {
    const std::size_t pos = pos_;
    const int line = line_, column = column_;
    const bool started = started_;
    try {
      return read_record(record);
    } catch (const NeedMore&) {
      pos_ = pos, line_ = line, column_ = column, started_ = started;
      read_on();
    }
  }
}

std::vector<CsvRecord> CsvReader::records() {
  std::vector<CsvRecord> out;
  for (CsvRecord r; next(r);) out.push_back(r);
  return out;
}

bool CsvReader::at_line_end() { return !more() || text_[pos_] == '\n' || text_[pos_] == '\r'; }

// After LF, CR LF or a lone CR.
void CsvReader::end_line() {
  if (more() && text_[pos_++] == '\r' && more() && text_[pos_] == '\n') ++pos_;
  ++line_;
  column_ = 1;
}

void CsvReader::skip_blanks() {
  while (more() && is_blank(text_[pos_])) ++pos_, ++column_;
}

bool CsvReader::read_record(CsvRecord& record) {
  if (!started_) {
    if (text_.size() - pos_ < 3 && !done_) throw NeedMore{};
    if (text_.compare(pos_, 3, "\xEF\xBB\xBF") == 0) pos_ += 3;  // a UTF-8 byte order mark
    started_ = true;
  }
  while (true) {  // blank lines
    skip_blanks();
    if (!more()) return false;
    if (!at_line_end()) break;
    end_line();
  }
  record.line = line_;
  std::size_t n = 0;
  while (true) {
    if (n == record.fields.size()) record.fields.emplace_back();
    read_field(record.fields[n++]);
    if (more() && text_[pos_] == ',') {
      ++pos_, ++column_;
      continue;
    }
    if (more()) end_line();
    break;
  }
  record.fields.resize(n);
  return true;
}

// From the field's first character to the comma or line end after it (not read).
void CsvReader::read_field(CsvField& field) {
  skip_blanks();
  field.line = line_;
  field.column = column_;
  field.text.clear();
  if (more() && text_[pos_] == '"') {
    read_quoted(field);
    return;
  }
  // A tight loop over the window (a log read back is millions of fields), then where it stopped.
  const char* const text = text_.data();
  const std::size_t start = pos_, size = text_.size();
  std::size_t stop = start, end = start;  // end: after the last character that is not a blank
  int column = column_;
  for (; stop < size; ++stop) {
    const char c = text[stop];
    if (c == ',' || c == '\n' || c == '\r' || c == '"') break;
    column += starts_character(c);
    if (!is_blank(c)) end = stop + 1;
  }
  pos_ = stop;
  column_ = column;
  if (more() && text[stop] == '"')
    throw refusal(line_, column_, "a quote in the middle of a field",
                  "a field with quotes is quoted whole, its quotes doubled (RFC 4180)");
  field.text.assign(text + start, end - start);
}

// From the opening quote to the comma or line end after the closing one; "" is a quote.
void CsvReader::read_quoted(CsvField& field) {
  ++pos_, ++column_;
  while (true) {
    if (!more())
      throw refusal(field.line, field.column, "a quoted field is never closed",
                    "close it with a quote; a quote inside it is written twice");
    const char c = text_[pos_];
    if (c == '"') {
      ++pos_, ++column_;
      if (more() && text_[pos_] == '"') {
        field.text += '"';
        ++pos_, ++column_;
        continue;
      }
      break;
    }
    if (c == '\n' || c == '\r') {
      const std::size_t from = pos_;
      end_line();
      field.text.append(text_, from, pos_ - from);  // the line break as written
      continue;
    }
    field.text += c;
    ++pos_;
    if (starts_character(c)) ++column_;
  }
  skip_blanks();
  if (!at_line_end() && text_[pos_] != ',') throw refusal(line_, column_, "text after a quoted field's closing quote");
}

std::vector<std::string> split_csv_line(const std::string& text) {
  CsvReader reader(text, {});
  CsvRecord record;
  if (!reader.next(record)) return {""};
  return record.texts();
}

CsvNumber parse_csv_number(std::string_view text, double& value) {
  if (text.empty()) return CsvNumber::Empty;
  const char* begin = text.data();
  const char* const end = text.data() + text.size();
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') ++begin;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || stop != end) return CsvNumber::NotANumber;
  return std::isfinite(value) ? CsvNumber::Ok : CsvNumber::NotFinite;
}

std::string csv_field(std::string_view text) {
  const bool quote = text.find_first_of(",\"\n\r") != std::string_view::npos ||
                     (!text.empty() && (is_blank(text.front()) || is_blank(text.back())));
  if (!quote) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k) line += ',';
    line += csv_field(fields[k]);
  }
  line += '\n';
  return line;
}

std::string csv_number(double x) {
  char buffer[kCsvNumberChars];
  return std::string(buffer, write_csv_number(buffer, x));
}

}  // namespace blockrun
