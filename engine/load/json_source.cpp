#include "engine/load/json_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <tuple>
#include <unordered_set>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace blockrun {

std::string pointer_join(const std::string& pointer, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return pointer + "/" + escaped;
}

std::string pointer_join(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::string JsonDocument::member_key(std::uint32_t node, std::string_view key) {
  std::string k = std::to_string(node);
  k += ':';
  k += key;
  return k;
}

namespace {
// The value of a node as nlohmann's JSON, its children (an object's members but those left out)
// below it. The parser refused anything nested deeper than kMaxJsonDepth, so the recursion is as
// deep at most.
Json build(const JsonDocument& doc, std::uint32_t node, std::initializer_list<std::string_view> left_out = {}) {
  const JsonDocument::Node& n = doc.nodes[node];
  switch (n.value_kind()) {
    case JsonKind::Null: return Json(nullptr);
    case JsonKind::Boolean: return Json(n.boolean());
    case JsonKind::Integer: return Json(static_cast<Json::number_integer_t>(n.integer()));
    case JsonKind::Unsigned: return Json(static_cast<Json::number_unsigned_t>(n.unsigned_integer()));
    case JsonKind::Float: return Json(static_cast<Json::number_float_t>(n.number()));
    case JsonKind::String: return Json(std::string(doc.string(node)));
    case JsonKind::Array: {
      Json array = Json::array();
      auto& elements = array.get_ref<Json::array_t&>();
      elements.reserve(n.count());
      for (std::uint32_t i = 0; i < n.count(); ++i) elements.push_back(build(doc, doc.children[n.first() + i]));
      return array;
    }
    case JsonKind::Object: {
      Json object = Json::object();
      // Appended without the ordered object's search for each key: the parser refused duplicates.
      auto& members = static_cast<Json::object_t::Container&>(object.get_ref<Json::object_t&>());
      members.reserve(n.count());
      for (std::uint32_t i = 0; i < n.count(); ++i) {
        const std::uint32_t child = doc.children[n.first() + i];
        const std::string_view key = doc.key(child);
        if (std::find(left_out.begin(), left_out.end(), key) != left_out.end()) continue;
        members.emplace_back(std::string(key), build(doc, child));
      }
      return object;
    }
  }
  return Json();
}
}  // namespace

Json JsonDocument::json(std::uint32_t node) const { return node < nodes.size() ? build(*this, node) : Json(); }

Json JsonDocument::json_without(std::uint32_t node, std::initializer_list<std::string_view> keys) const {
  return node < nodes.size() ? build(*this, node, keys) : Json();
}

std::optional<std::uint32_t> JsonDocument::child(std::uint32_t node, std::string_view token) const {
  if (node >= nodes.size() || !nodes[node].is_container()) return {};
  const Node& n = nodes[node];
  if (n.is_array()) {
    std::size_t index = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), index);
    if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || index >= n.count()) return {};
    return children[n.first() + index];
  }
  if (n.count() > kIndexedObject) {
    const auto it = members.find(member_key(node, token));
    if (it == members.end()) return {};
    return it->second;
  }
  for (std::uint32_t i = n.first(); i < n.first() + n.count(); ++i)
    if (key(children[i]) == token) return children[i];
  return {};
}

Where JsonDocument::where_of(std::uint32_t node) const {
  Where w;
  w.file = file;
  if (node < nodes.size()) {
    std::tie(w.line, w.column) = position(node);
  }
  return w;
}

std::pair<int, int> JsonDocument::position_of_offset(std::uint32_t offset) const {
  if (line_starts.empty()) return {1, static_cast<int>(offset) + 1};
  const auto after = std::upper_bound(line_starts.begin(), line_starts.end(), offset);
  const auto line = static_cast<int>(after - line_starts.begin());
  return {line, static_cast<int>(offset - *(after - 1)) + 1};
}

Where JsonDocument::where(const std::string& pointer) const {
  Where w;
  w.file = file;
  if (nodes.empty()) return w;
  std::uint32_t node = 0;
  std::tie(w.line, w.column) = position(0);
  // Walk the pointer's tokens ("/a~1b/3" -> "a/b", "3") as far as they lead.
  std::size_t at = 0;
  std::string token;
  while (at < pointer.size() && pointer[at] == '/') {
    const std::size_t end = std::min(pointer.find('/', at + 1), pointer.size());
    token.clear();
    for (std::size_t i = at + 1; i < end; ++i) {
      if (pointer[i] == '~' && i + 1 < end && (pointer[i + 1] == '0' || pointer[i + 1] == '1')) {
        token += pointer[i + 1] == '0' ? '~' : '/';
        ++i;
      } else {
        token += pointer[i];
      }
    }
    at = end;
    const std::optional<std::uint32_t> next = child(node, token);
    if (!next) return w;
    node = *next;
    std::tie(w.line, w.column) = position(node);
  }
  return w;
}


namespace {

// Where the reader is: the offset of the next character it will read.
struct Cursor {
  std::size_t offset = 0;
};

// The line and column of an offset, counted in the text (for a refusal while the document's
// table of lines is not made yet).
Where where_in_text(const std::string& file, const std::string& text, std::size_t offset) {
  Where w;
  w.file = file;
  w.line = 1;
  w.column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++w.line;
      w.column = 1;
    } else {
      ++w.column;
    }
  }
  return w;
}

// A character iterator that keeps the offset of the next character to be read.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char* begin, Cursor* cursor) : p_(p), begin_(begin), cursor_(cursor) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    cursor_->offset = static_cast<std::size_t>(p_ - begin_);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char* begin_;
  Cursor* cursor_;
};

// Builds the document's nodes from nlohmann's SAX events (or the quick reader's, which are the
// same), and records where each value starts.
class PositionedBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  PositionedBuilder(JsonDocument& doc, const Cursor& cursor, const std::string& text)
      : doc_(doc), cursor_(cursor), text_(text) {
    // The pool begins with the text itself, so that a string or key written without escapes (most)
    // is where it is written; the others are appended unescaped, shorter than as written, so the
    // pool never outgrows twice the text and, reserved once, never moves.
    if (text.size() > 0x7FFFFFFFu) refuse_too_long("the text");
    doc_.strings.reserve(2 * text.size());
    doc_.strings.assign(text);
    // A value takes some 8 bytes of text in a diagram (a large one has about as many nodes as
    // that): reserved so, the node table is seldom copied as it grows.
    doc_.nodes.reserve(text.size() / 8 + 1);
    doc_.children.reserve(text.size() / 8 + 1);
  }

  bool null() { return add(JsonKind::Null), true; }
  bool boolean(bool v) { return add(JsonKind::Boolean).low = v, true; }
  bool number_integer(number_integer_t v) { return add(JsonKind::Integer).set_scalar(std::int64_t{v}), true; }
  bool number_unsigned(number_unsigned_t v) { return add(JsonKind::Unsigned).set_scalar(std::uint64_t{v}), true; }
  bool number_float(number_float_t v, const string_t&) { return add(JsonKind::Float).set_scalar(double{v}), true; }
  bool string(string_t& v) { return string(std::string_view(v)); }
  bool string(std::string_view v) {
    const std::uint32_t offset = pool(v);
    JsonDocument::Node& n = add(JsonKind::String);
    n.low = offset;
    n.high = static_cast<std::uint32_t>(v.size());
    return true;
  }
  bool binary(binary_t&) { return null(); }
  bool start_object(std::size_t) { return open(JsonKind::Object); }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(JsonKind::Array); }
  bool end_array() { return close(); }
  bool key(string_t& k) { return key(std::string_view(k)); }
  bool key(std::string_view k) {
    const std::uint32_t offset = pool(k);
    if (k.size() >= (1u << 27)) refuse_too_long("a key");
    if (is_duplicate(stack_[depth_ - 1], std::string_view(doc_.strings.data() + offset, k.size()))) refuse_duplicate(k);
    member_ = new_node();
    JsonDocument::Node& n = doc_.nodes[member_];
    n.key_offset = offset;
    n.key_length = static_cast<std::uint32_t>(k.size());
    return true;
  }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& ex) {
    Where w;
    w.file = doc_.file;
    w.line = 1;
    w.column = 1;
    const bool in_string = std::string_view(ex.what()).find("invalid string") != std::string_view::npos;
    const std::size_t start = in_string ? std::max<std::size_t>(byte, 1) : token_start(byte);
    for (std::size_t i = 0; i + 1 < start && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++w.line;
        w.column = 1;
      } else {
        ++w.column;
      }
    }
    // nlohmann says "[json.exception.parse_error.101] parse error at line 4, column 4: syntax
    // error while parsing value - unexpected ']'": keep what follows the last " - " or "] ".
    std::string what = ex.what();
    const auto dash = what.rfind(" - ");
    const auto bracket = what.find("] ");
    if (dash != std::string::npos) what = what.substr(dash + 3);
    else if (bracket != std::string::npos) what = what.substr(bracket + 2);
    if (what.find("number overflow") != std::string::npos)
      throw Error("number is not finite: " + what, w, "write infinity as \"inf\", and only where a limit is meant");
    throw Error("malformed JSON: " + what, w);
  }

 private:
  // nlohmann's `byte` (1-based) is the last character it read: the end of the offending token, or
  // the character after a literal or number that it could not end. The 1-based position of the
  // token's first character instead, so that the message points where a reader looks: the "t" of
  // `tru`, the opening quote of an unexpected string, the first digit of an overflowing number.
  // (A bad character inside a string, a raw line break, is pointed at itself by the caller.)
  std::size_t token_start(std::size_t byte) const {
    if (byte == 0 || text_.empty()) return 1;
    if (byte > text_.size()) return byte;  // the end of the input: just past the last character
    std::size_t i = byte - 1;
    const auto word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
    };
    if (text_[i] == '"') {  // a string's closing quote: back to its opening one
      for (std::size_t j = i; j-- > 0;) {
        if (text_[j] != '"') continue;  // (counting backslashes only before quotes keeps this linear)
        std::size_t backslashes = 0;
        while (backslashes < j && text_[j - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) return j + 1;
      }
      return i + 1;
    }
    if (!word(text_[i]) && i > 0 && word(text_[i - 1])) --i;  // the character that ended a literal
    while (word(text_[i]) && i > 0 && word(text_[i - 1])) --i;
    return i + 1;
  }

  // An open array or object. Frames are reused from one container to the next at the same
  // depth, so their buffers stop allocating once the parser has seen each depth once.
  struct Frame {
    std::uint32_t node = 0;
    bool is_array = false;
    std::vector<std::uint32_t> children;   // its children's nodes so far
    std::unordered_set<std::string_view> keys;  // an object's keys (in the pool), once it has more than kIndexedObject
  };

  // A set per big object (its keys are views of the pool, which never moves); a small one is
  // searched in place.
  bool is_duplicate(Frame& top, std::string_view k) {
    if (top.children.size() < JsonDocument::kIndexedObject) {
      for (const std::uint32_t child : top.children)
        if (doc_.key(child) == k) return true;
      return false;
    }
    if (top.keys.empty())
      for (const std::uint32_t child : top.children) top.keys.insert(doc_.key(child));
    return !top.keys.insert(k).second;
  }

  // Where `v` is in the pool: in place when it is part of the text, appended otherwise.
  std::uint32_t pool(std::string_view v) {
    if (v.data() >= text_.data() && v.data() + v.size() <= text_.data() + text_.size())
      return static_cast<std::uint32_t>(v.data() - text_.data());
    const std::size_t offset = doc_.strings.size();
    if (offset + v.size() > doc_.strings.capacity()) refuse_too_long("the text");
    doc_.strings.append(v);
    return static_cast<std::uint32_t>(offset);
  }
  // The refusals, out of line: the code that makes a message kept apart from the parser's own.
  [[noreturn, gnu::noinline, gnu::cold]] void refuse_duplicate(std::string_view k) const {
    throw Error("duplicate key '" + std::string(k) + "' (JSON would silently keep only the last)",
                where_in_text(doc_.file, text_, cursor_.offset));
  }
  [[noreturn, gnu::noinline, gnu::cold]] void refuse_too_deep() const {
    const Where w = where_in_text(doc_.file, text_, cursor_.offset - 1);  // the bracket just read
    throw Error("arrays and objects nested more than " + std::to_string(kMaxJsonDepth) + " deep", w,
                "a diagram needs a few levels; this looks like a generated or damaged file");
  }
  [[noreturn, gnu::noinline, gnu::cold]] void refuse_too_long(const char* what) const {
    throw Error(std::string(what) + " is too long for a JSON document here (2 GB in all, 128 MB a key)",
                Where::in_file(doc_.file));
  }

  std::uint32_t new_node() {
    JsonDocument::Node n;
    n.offset = static_cast<std::uint32_t>(cursor_.offset);
    doc_.nodes.push_back(n);
    return static_cast<std::uint32_t>(doc_.nodes.size() - 1);
  }

  // A value where the parser is: the root, an array's next element or the member whose key was
  // just read. Returns its node's index.
  std::uint32_t place(JsonKind kind) {
    std::uint32_t node = 0;
    if (depth_ == 0) {
      node = new_node();
    } else {
      Frame& top = stack_[depth_ - 1];
      node = top.is_array ? new_node() : member_;
      top.children.push_back(node);
    }
    doc_.nodes[node].kind = static_cast<std::uint32_t>(kind);
    return node;
  }
  JsonDocument::Node& add(JsonKind kind) { return doc_.nodes[place(kind)]; }
  bool open(JsonKind kind) {
    if (depth_ >= static_cast<std::size_t>(kMaxJsonDepth)) refuse_too_deep();
    const std::uint32_t node = place(kind);
    if (depth_ == stack_.size()) stack_.emplace_back();
    Frame& frame = stack_[depth_++];
    frame.node = node;
    frame.is_array = kind == JsonKind::Array;
    frame.children.clear();
    frame.keys.clear();
    return true;
  }
  // The container is complete: its children go into the document, and (a big object's) keys into
  // its index.
  bool close() {
    Frame& frame = stack_[--depth_];
    JsonDocument::Node& node = doc_.nodes[frame.node];
    node.low = static_cast<std::uint32_t>(doc_.children.size());
    node.high = static_cast<std::uint32_t>(frame.children.size());
    doc_.children.insert(doc_.children.end(), frame.children.begin(), frame.children.end());
    if (!frame.is_array && node.count() > JsonDocument::kIndexedObject)
      for (const std::uint32_t child : frame.children)
        doc_.members.emplace(JsonDocument::member_key(frame.node, doc_.key(child)), child);
    return true;
  }

  JsonDocument& doc_;
  const Cursor& cursor_;
  const std::string& text_;
  std::vector<Frame> stack_;  // stack_[0 .. depth_) are open
  std::size_t depth_ = 0;
  std::uint32_t member_ = 0;  // the node of the member whose key was just read
};

// A reader for the common case, 4 times quicker than nlohmann's lexer over CountingIterator: it
// reads the text in place and feeds the same PositionedBuilder, with the cursor where nlohmann's
// reader would have left it at each value (just past the token, and past the character that ended
// a number). It knows only plain JSON: at anything else (non-ASCII text, a \u escape, a number
// out of double's range, any error) it gives up, and the text is read again by nlohmann, whose
// messages and positions are the ones refusals give.
class QuickReader {
 public:
  QuickReader(const std::string& text, Cursor& cursor, PositionedBuilder& builder)
      : p_(text.data()), begin_(text.data()), end_(text.data() + text.size()), cursor_(cursor), builder_(builder) {}

  // False: not read (the builder may hold part of the document).
  bool read() {
    skip_space();
    if (!value(0)) return false;
    skip_space();
    return p_ == end_;
  }

 private:
  // The cursor at `consumed`, the characters before it read.
  void at(const char* consumed) { cursor_.offset = static_cast<std::size_t>(consumed - begin_); }
  void skip_space() {
    if (p_ < end_ && static_cast<unsigned char>(*p_) > ' ') return;  // the usual case: no space at all
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  bool value(int depth) {
    if (p_ == end_) return false;
    switch (*p_) {
      case '{': return object(depth);
      case '[': return array(depth);
      case '"': {
        std::string_view s;
        if (!string(s)) return false;
        at(p_);
        return builder_.string(s);
      }
      case 't': return literal("true") && (at(p_), builder_.boolean(true));
      case 'f': return literal("false") && (at(p_), builder_.boolean(false));
      case 'n': return literal("null") && (at(p_), builder_.null());
      default: return number();
    }
  }
  bool literal(std::string_view word) {
    if (static_cast<std::size_t>(end_ - p_) < word.size() || std::string_view(p_, word.size()) != word) return false;
    p_ += word.size();
    return true;
  }
  bool object(int depth) {
    if (depth >= kMaxJsonDepth) return false;
    ++p_;
    at(p_);
    builder_.start_object(0);
    skip_space();
    if (p_ < end_ && *p_ == '}') return close(&PositionedBuilder::end_object);
    for (;;) {
      std::string_view key;
      if (p_ == end_ || *p_ != '"' || !string(key)) return false;
      at(p_);
      builder_.key(key);
      skip_space();
      if (p_ == end_ || *p_ != ':') return false;
      ++p_;
      skip_space();
      if (!value(depth + 1)) return false;
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == '}') return close(&PositionedBuilder::end_object);
      if (*p_ != ',') return false;
      ++p_;
      skip_space();
    }
  }
  bool array(int depth) {
    if (depth >= kMaxJsonDepth) return false;
    ++p_;
    at(p_);
    builder_.start_array(0);
    skip_space();
    if (p_ < end_ && *p_ == ']') return close(&PositionedBuilder::end_array);
    for (;;) {
      if (!value(depth + 1)) return false;
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == ']') return close(&PositionedBuilder::end_array);
      if (*p_ != ',') return false;
      ++p_;
      skip_space();
    }
  }
  bool close(bool (PositionedBuilder::*end)()) {
    ++p_;
    at(p_);
    return (builder_.*end)();
  }
  // A string at its opening quote, without \u escapes or non-ASCII characters: its characters,
  // a view of the text itself when it has no escape (most), of `unescaped_` otherwise.
  bool string(std::string_view& out) {
    const char* const begin = ++p_;
    p_ = plain_end(p_, end_);
    if (p_ < end_ && *p_ == '"') {
      out = std::string_view(begin, static_cast<std::size_t>(p_++ - begin));
      return true;
    }
    return escaped_string(begin, out);
  }
  // The rest of a string that has an escape (or is not plain ASCII, or not closed), from where
  // plain_end stopped; kept out of line, so that the usual strings' code stays small.
  [[gnu::noinline]] bool escaped_string(const char* begin, std::string_view& out) {
    unescaped_.assign(begin, p_);
    while (p_ < end_ && *p_ != '"') {
      const unsigned char c = static_cast<unsigned char>(*p_++);
      if (c < 0x20 || c >= 0x80) return false;
      if (c != '\\') {
        unescaped_ += static_cast<char>(c);
        continue;
      }
      if (p_ == end_) return false;
      switch (*p_++) {
        case '"': unescaped_ += '"'; break;
        case '\\': unescaped_ += '\\'; break;
        case '/': unescaped_ += '/'; break;
        case 'b': unescaped_ += '\b'; break;
        case 'f': unescaped_ += '\f'; break;
        case 'n': unescaped_ += '\n'; break;
        case 'r': unescaped_ += '\r'; break;
        case 't': unescaped_ += '\t'; break;
        default: return false;
      }
    }
    if (p_ == end_) return false;
    ++p_;
    out = unescaped_;
    return true;
  }
  // JSON's number grammar; integers as nlohmann keeps them (unsigned, or signed when negative,
  // a double when they do not fit).
  bool number() {
    const char* const begin = p_;
    const auto digits = [this] {
      const char* const from = p_;
      while (p_ < end_ && *p_ >= '0' && *p_ <= '9') ++p_;
      return p_ > from;
    };
    const bool negative = p_ < end_ && *p_ == '-';
    if (negative) ++p_;
    if (p_ < end_ && *p_ == '0') ++p_;
    else if (!digits()) return false;
    bool integer = true;
    if (p_ < end_ && *p_ == '.') {
      ++p_;
      if (!digits()) return false;
      integer = false;
    }
    if (p_ < end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      if (p_ < end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (!digits()) return false;
      integer = false;
    }
    at(p_ < end_ ? p_ + 1 : p_);  // nlohmann has read the character after the number
    if (integer && negative) {
      std::int64_t v = 0;
      if (const auto r = std::from_chars(begin, p_, v); r.ec == std::errc() && r.ptr == p_) return builder_.number_integer(v);
    } else if (integer) {
      std::uint64_t v = 0;
      if (const auto r = std::from_chars(begin, p_, v); r.ec == std::errc() && r.ptr == p_) return builder_.number_unsigned(v);
    }
    double v = 0;
    const auto r = std::from_chars(begin, p_, v);
    if (r.ec != std::errc() || r.ptr != p_) return false;  // out of range (or below it): nlohmann decides
    return builder_.number_float(v, empty_);
  }

  // The characters a string holds as they are: printable ASCII but the quote and the backslash.
  static constexpr auto kPlain = [] {
    std::array<bool, 256> plain{};
    for (int c = 0x20; c < 0x80; ++c) plain[c] = c != '"' && c != '\\';
    return plain;
  }();
  // The first character from p on that is not kPlain (or end): sixteen at a time where the CPU
  // compares that many at once (every x86-64 does), the rest one by one.
  static const char* plain_end(const char* p, const char* end) {
#if defined(__SSE2__)
    const __m128i quote = _mm_set1_epi8('"'), backslash = _mm_set1_epi8('\\'), space = _mm_set1_epi8(0x20);
    while (end - p >= 16) {
      const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      // Compared as signed bytes, below ' ' is a control character or (negative) one of 0x80 or more.
      const __m128i stop = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(c, quote), _mm_cmpeq_epi8(c, backslash)),
                                        _mm_cmplt_epi8(c, space));
      if (const int mask = _mm_movemask_epi8(stop); mask != 0) return p + __builtin_ctz(static_cast<unsigned>(mask));
      p += 16;
    }
#endif
    while (p < end && kPlain[static_cast<unsigned char>(*p)]) ++p;
    return p;
  }

  const char* p_;
  const char* const begin_;
  const char* const end_;
  Cursor& cursor_;
  PositionedBuilder& builder_;
  std::string unescaped_;  // the last string that had escapes
  const std::string empty_;
};

}  // namespace

namespace {
void index_lines(JsonDocument& doc, const std::string& text) {
  doc.line_starts.assign(1, 0);
  for (const char* p = text.data(), *end = p + text.size();;) {
    p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!p) break;
    doc.line_starts.push_back(static_cast<std::uint32_t>(++p - text.data()));
  }
}
}  // namespace

std::shared_ptr<const JsonDocument> parse_json_text(const std::string& text, const std::string& file) {
  auto doc = std::make_shared<JsonDocument>();
  doc->file = file;
  try {
    Cursor cursor;
    PositionedBuilder builder(*doc, cursor, text);
    if (QuickReader(text, cursor, builder).read()) {
      index_lines(*doc, text);
      return doc;
    }
  } catch (const Error&) {
    // a duplicate key or the like: told by nlohmann's reader below, as it always has been
  }
  return parse_json_text_by_nlohmann(text, file);
}

std::shared_ptr<const JsonDocument> parse_json_text_by_nlohmann(const std::string& text, const std::string& file) {
  auto doc = std::make_shared<JsonDocument>();
  doc->file = file;
  Cursor cursor;
  PositionedBuilder builder(*doc, cursor, text);
  CountingIterator first(text.data(), text.data(), &cursor);
  CountingIterator last(text.data() + text.size(), text.data(), &cursor);
  Json::sax_parse(first, last, &builder);
  index_lines(*doc, text);
  return doc;
}

std::shared_ptr<const JsonDocument> parse_json_file(const std::string& path) {
  // A folder opens as a stream whose size is the largest offset there is.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error("'" + path + "' is a folder, not a JSON file", {}, "name a .json file in it");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Where w;
    w.file = path;
    throw Error("cannot open file", w, "check the path; paths in a diagram are relative to the diagram's folder");
  }
  // Read at its size in one go (a stringstream copied a 10 MB diagram twice).
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), size);
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  if (size < 0 || !in) {  // not a plain file (a pipe): read as it comes
    in.clear();
    in.seekg(0, std::ios::beg);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return parse_json_text(text, path);
}

}  // namespace blockrun
