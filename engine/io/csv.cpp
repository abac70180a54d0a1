#include "engine/io/csv.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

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

// ---- 17 significant digits (write_17_significant_digits)

namespace {

__extension__ using u128 = unsigned __int128;  // GCC and clang's; __extension__: not ISO C++

// 10^k ~= significand * 2^exponent with significand in [2^127, 2^128), rounded down: the
// significand is below the exact one by less than 1.
struct PowerOfTen {
  u128 significand;
  int exponent;
};
// 10^(16 - E) for every decimal exponent E of a finite double (-324 .. 308), and one more.
constexpr int kMinPowerOfTen = -293, kMaxPowerOfTen = 340;
using PowerTable = std::array<PowerOfTen, kMaxPowerOfTen - kMinPowerOfTen + 1>;

constexpr PowerTable make_powers_of_ten() {
  PowerTable out{};
  constexpr int kLimbs = 24;  // 1536 bits: 10^340 and 2^1535 / 10^293 to well beyond 128 bits
  using Big = std::array<std::uint64_t, kLimbs>;  // little-endian
  // The top 128 bits of n, and how many bits are below them.
  const auto top = [](const Big& n, int& below) {
    int high = kLimbs - 1;
    while (n[high] == 0) --high;
    const int bits = high * 64 + 64 - std::countl_zero(n[high]);
    below = bits - 128;
    u128 v = 0;
    for (int b = bits - 1; b >= bits - 128; --b) v = v << 1 | (b >= 0 && (n[b / 64] >> (b % 64) & 1) ? 1 : 0);
    return v;
  };
  Big n{};
  n[0] = 1;  // 10^k, exactly
  for (int k = 0; k <= kMaxPowerOfTen; ++k) {
    int below = 0;
    out[k - kMinPowerOfTen].significand = top(n, below);
    out[k - kMinPowerOfTen].exponent = below;
    std::uint64_t carry = 0;
    for (auto& limb : n) {
      const u128 v = static_cast<u128>(limb) * 10 + carry;
      limb = static_cast<std::uint64_t>(v);
      carry = static_cast<std::uint64_t>(v >> 64);
    }
  }
  constexpr int kB = kLimbs * 64 - 1;
  n = {};
  n[kLimbs - 1] = std::uint64_t{1} << 63;  // 2^kB, divided by 10 again and again: floor(2^kB / 10^j), exactly
  for (int j = 1; j <= -kMinPowerOfTen; ++j) {
    u128 rest = 0;
    for (int i = kLimbs - 1; i >= 0; --i) {
      const u128 v = rest << 64 | n[i];
      n[i] = static_cast<std::uint64_t>(v / 10);
      rest = v % 10;
    }
    int below = 0;
    out[-j - kMinPowerOfTen].significand = top(n, below);
    out[-j - kMinPowerOfTen].exponent = below - kB;
  }
  return out;
}
constexpr PowerTable kPowersOfTen = make_powers_of_ten();

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The 8 decimal digits of v < 10^8, one a byte, the first in the lowest byte (so in memory order
// on a little-endian machine): the value split in halves, quarters and digits in the lanes of
// one 64-bit word, each division by 100 or 10 a multiplication and a shift exact for the lane's
// range (x / 100 = x 10486 >> 20 for x < 43,699; x / 10 = x 103 >> 10 for x < 179).
constexpr std::uint64_t eight_digits(std::uint32_t v) {
  const std::uint64_t halves = (v / 10000) | static_cast<std::uint64_t>(v % 10000) << 32;
  const std::uint64_t hundreds = (halves * 10486 >> 20) & 0x0000007F0000007F;
  const std::uint64_t quarters = hundreds | (halves - hundreds * 100) << 16;
  const std::uint64_t tens = (quarters * 103 >> 10) & 0x000F000F000F000F;
  return tens | (quarters - tens * 10) << 8;
}
static_assert(eight_digits(12345678) == 0x0807060504030201 && eight_digits(99999999) == 0x0909090909090909 &&
              eight_digits(0) == 0 && eight_digits(10000000) == 1);
static_assert(std::endian::native == std::endian::little, "eight_digits lays digits out for a little-endian machine");
constexpr std::uint64_t kAsciiZeros = 0x3030303030303030;

// m 2^q 10^k (m < 2^53) rounded to an integer, when the table's 128 bits decide it: the integer
// part and whether to round up. False for a tie (exactly half) and within the table's error of
// half, where only the exact value decides.
[[gnu::always_inline]] inline bool round_scaled(std::uint64_t m, int q, int k, std::uint64_t& integer, bool& round_up) {
  const PowerOfTen& p = kPowersOfTen[k - kMinPowerOfTen];
  const u128 low_product = static_cast<u128>(m) * static_cast<std::uint64_t>(p.significand);
  const u128 high = static_cast<u128>(m) * static_cast<std::uint64_t>(p.significand >> 64) + (low_product >> 64);
  const std::uint64_t low = static_cast<std::uint64_t>(low_product);
  // m * significand = high 2^64 + low, and the value is that times 2^(q + exponent): its
  // fraction is the `shift` bits below the integer part (shift in 70 .. 127 for the k asked).
  const int shift = -(q + p.exponent);
  integer = static_cast<std::uint64_t>(high >> (shift - 64));
  const u128 fraction_high = high & ((static_cast<u128>(1) << (shift - 64)) - 1);
  const u128 half_high = static_cast<u128>(1) << (shift - 65);
  // The exact fraction is in [fraction, fraction + m): the significand is low by less than 1.
  if (fraction_high > half_high || (fraction_high == half_high && low != 0)) {
    round_up = true;
    return true;
  }
  if (fraction_high < half_high &&
      (half_high - fraction_high >= 2 || static_cast<u128>(low) + m <= static_cast<u128>(1) << 64)) {
    round_up = false;
    return true;
  }
  return false;
}

char* write_by_to_chars(char* p, double x) {
  return std::to_chars(p, p + kCsvNumberChars, x, std::chars_format::general, 17).ptr;
}

}  // namespace

char* write_17_significant_digits(char* p, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>(bits >> 52 & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  if (bits << 1 == 0) {  // 0 and -0, as %g writes them
    if (bits) *p++ = '-';
    *p++ = '0';
    return p;
  }
  if (biased == 0x7ff) return write_by_to_chars(p, x);  // inf, nan
  int q = -1074;  // |x| = m 2^q
  if (biased != 0) {
    m |= std::uint64_t{1} << 52;
    q = biased - 1075;
  }
  // The decimal exponent: floor(e2 log10 2) (exact for |e2| < 1650) or one more.
  const int e2 = q + 63 - std::countl_zero(m);  // 2^e2 <= |x| < 2^(e2 + 1)
  int e10 = static_cast<int>((static_cast<std::int64_t>(e2) * 78913) >> 18);
  constexpr std::uint64_t k1e16 = 10000000000000000, k1e17 = 100000000000000000;
  std::uint64_t d = 0;  // the 17 digits
  bool up = false;
  if (!round_scaled(m, q, 16 - e10, d, up)) return write_by_to_chars(p, x);
  if (d >= k1e17) {
    ++e10;
    if (!round_scaled(m, q, 16 - e10, d, up)) return write_by_to_chars(p, x);
  }
  d += up ? 1 : 0;
  if (d == k1e17) {  // 9.99..95 and above rounds to the next power of ten
    d = k1e16;
    ++e10;
  }
  // The digits, then the count left when printf's %g drops the trailing zeros: a zero digit is a
  // zero byte, the last ones the word's highest.
  const auto first = static_cast<std::uint32_t>(d / k1e16);
  const std::uint64_t rest = d - first * k1e16;
  const std::uint64_t middle = eight_digits(static_cast<std::uint32_t>(rest / 100000000)),
                      last = eight_digits(static_cast<std::uint32_t>(rest % 100000000));
  const int n = last ? 17 - std::countl_zero(last) / 8 : middle ? 9 - std::countl_zero(middle) / 8 : 1;
  char digits[40];  // 17 and room for the fixed-size copies below
  digits[0] = static_cast<char>('0' + first);
  const std::uint64_t middle_text = middle + kAsciiZeros, last_text = last + kAsciiZeros;
  std::memcpy(digits + 1, &middle_text, 8);
  std::memcpy(digits + 9, &last_text, 8);
  // Copies are of 16 or 17 bytes whatever the count (no call to memcpy), the pointer advanced by
  // the count: what lies beyond is overwritten by what follows, or left unused.
  if (bits >> 63) *p++ = '-';
  if (e10 >= -4 && e10 < 17) {  // %g's fixed notation
    if (e10 < 0) {
      std::memcpy(p, "0.000", 5);
      p += 1 - e10;
      std::memcpy(p, digits, 17);
      return p + n;
    }
    const int whole = e10 + 1;  // digits beyond n are zeros
    std::memcpy(p, digits, 17);
    p += whole;
    if (n <= whole) return p;
    *p++ = '.';
    std::memcpy(p, digits + whole, 16);
    return p + (n - whole);
  }
  *p++ = digits[0];  // scientific: d.dddde+XX, at least two digits of exponent
  if (n > 1) {
    *p++ = '.';
    std::memcpy(p, digits + 1, 16);
    p += n - 1;
  }
  *p++ = 'e';
  *p++ = e10 < 0 ? '-' : '+';
  int e = e10 < 0 ? -e10 : e10;
  if (e >= 100) {
    *p++ = static_cast<char>('0' + e / 100);
    e %= 100;
  }
  std::memcpy(p, kDigitPairs + 2 * e, 2);
  return p + 2;
}

std::string csv_number(double x) {
  char buffer[kCsvNumberRoom];
  return std::string(buffer, write_csv_number(buffer, x));
}

}  // namespace blockrun
