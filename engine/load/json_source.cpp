#include "engine/load/json_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <unordered_set>
#include <vector>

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
// Empties every container below `value`, deepest first, so that each value is destroyed where it
// is. A parsed document is at most kMaxJsonDepth deep; below that (a root set by hand) nlohmann's
// destructor takes what is left.
void free_in_place(Json& value, int depth = 0) {
  if (depth > kMaxJsonDepth) return;
  if (value.is_array()) {
    auto& elements = value.get_ref<Json::array_t&>();
    for (Json& element : elements) free_in_place(element, depth + 1);
    elements.clear();
  } else if (value.is_object()) {
    auto& members = static_cast<Json::object_t::Container&>(value.get_ref<Json::object_t&>());
    for (auto& member : members) free_in_place(member.second, depth + 1);
    members.clear();
  }
}
}  // namespace

JsonDocument::~JsonDocument() { free_in_place(root); }

std::optional<std::uint32_t> JsonDocument::child(std::uint32_t node, std::string_view token) const {
  if (node >= nodes.size()) return {};
  const Node& n = nodes[node];
  if (n.is_array) {
    std::size_t index = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), index);
    if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || index >= n.count) return {};
    return children[n.first + index];
  }
  if (n.count > kIndexedObject) {
    const auto it = members.find(member_key(node, token));
    if (it == members.end()) return {};
    return it->second;
  }
  for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
    if (nodes[children[i]].key() == token) return children[i];
  return {};
}

Where JsonDocument::where_of(std::uint32_t node) const {
  Where w;
  w.file = file;
  if (node < nodes.size()) {
    w.line = nodes[node].line;
    w.column = nodes[node].column;
  }
  return w;
}

Where JsonDocument::where(const std::string& pointer) const {
  Where w;
  w.file = file;
  if (nodes.empty()) return w;
  std::uint32_t node = 0;
  w.line = nodes[0].line;
  w.column = nodes[0].column;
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
    w.line = nodes[node].line;
    w.column = nodes[node].column;
  }
  return w;
}

namespace {

struct Cursor {
  int line = 1;
  int column = 1;
};

// A character iterator that keeps the line and column of the next character to be read.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, Cursor* cursor) : p_(p), cursor_(cursor) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    if (*p_ == '\n') {
      ++cursor_->line;
      cursor_->column = 1;
    } else {
      ++cursor_->column;
    }
    ++p_;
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
  Cursor* cursor_;
};

// Builds the DOM like nlohmann's own SAX parser, and records where each value starts.
class PositionedBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  PositionedBuilder(JsonDocument& doc, const Cursor& cursor, const std::string& text)
      : doc_(doc), cursor_(cursor), text_(text) {}

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool v) { return add(Json(v)); }
  bool number_integer(number_integer_t v) { return add(Json(v)); }
  bool number_unsigned(number_unsigned_t v) { return add(Json(v)); }
  bool number_float(number_float_t v, const string_t&) { return add(Json(v)); }
  bool string(string_t& v) { return add(Json(std::move(v))); }  // the lexer clears its buffer before the next token
  bool binary(binary_t&) { return add(Json()); }
  bool start_object(std::size_t) { return open(Json::object(), false); }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(Json::array(), true); }
  bool end_array() { return close(); }
  bool key(string_t& k) {
    Frame& top = stack_[depth_ - 1];
    if (is_duplicate(top, k)) {
      Where w;
      w.file = doc_.file;
      w.line = cursor_.line;
      w.column = cursor_.column;
      throw Error("duplicate key '" + k + "' (JSON would silently keep only the last)", w);
    }
    key_ = std::move(k);
    member_ = new_node();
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
    Json* value = nullptr;
    std::uint32_t node = 0;
    std::vector<std::uint32_t> children;   // its children's nodes so far
    // An object's members so far, moved into it when it closes: the ordered object's own vector
    // holds pairs with a const key, which it copies (subtrees and all) each time it grows.
    std::vector<std::pair<std::string, Json>> members;
    std::unordered_set<std::string> keys;  // an object's keys, once it has more than kIndexedObject
  };

  // A set per big object: the ordered object's own lookup is linear, so checking through it
  // would make an object of n keys cost n^2; a small one is searched in place.
  bool is_duplicate(Frame& top, const std::string& k) {
    const auto& members = top.members;
    if (members.size() < JsonDocument::kIndexedObject) {
      for (const auto& member : members)
        if (member.first == k) return true;
      return false;
    }
    if (top.keys.empty())
      for (const auto& member : members) top.keys.insert(member.first);
    return !top.keys.insert(k).second;
  }

  std::uint32_t new_node() {
    JsonDocument::Node n;
    n.line = cursor_.line;
    n.column = cursor_.column;
    doc_.nodes.push_back(n);
    return static_cast<std::uint32_t>(doc_.nodes.size() - 1);
  }

  // Puts a value where the parser is: the root, an array's next element or the member whose
  // key was just read. Returns the value and its position node.
  std::pair<Json*, std::uint32_t> place(Json v) {
    if (depth_ == 0) {
      doc_.root = std::move(v);
      return {&doc_.root, new_node()};
    }
    Frame& top = stack_[depth_ - 1];
    if (top.value->is_array()) {
      top.value->push_back(std::move(v));
      const std::uint32_t node = new_node();
      top.children.push_back(node);
      return {&top.value->back(), node};
    }
    top.members.emplace_back(std::move(key_), std::move(v));  // the key is new (key() checked)
    top.children.push_back(member_);
    return {&top.members.back().second, member_};
  }
  bool add(Json v) {
    place(std::move(v));
    return true;
  }
  bool open(Json container, bool is_array) {
    if (depth_ >= static_cast<std::size_t>(kMaxJsonDepth)) {
      Where w;
      w.file = doc_.file;
      w.line = cursor_.line;
      w.column = std::max(1, cursor_.column - 1);  // the bracket just read
      throw Error("arrays and objects nested more than " + std::to_string(kMaxJsonDepth) + " deep", w,
                  "a diagram needs a few levels; this looks like a generated or damaged file");
    }
    const auto [value, node] = place(std::move(container));
    doc_.nodes[node].is_array = is_array;
    if (depth_ == stack_.size()) stack_.emplace_back();
    Frame& frame = stack_[depth_++];
    frame.value = value;
    frame.node = node;
    frame.children.clear();
    frame.members.clear();
    frame.keys.clear();
    return true;
  }
  // The container is complete: its children go into the document, and (an object's) their keys,
  // which stay where they are from now on (nlohmann keeps a container behind a pointer, so moving
  // the value that holds it moves no key).
  bool close() {
    Frame& frame = stack_[--depth_];
    JsonDocument::Node& node = doc_.nodes[frame.node];
    node.first = static_cast<std::uint32_t>(doc_.children.size());
    node.count = static_cast<std::uint32_t>(frame.children.size());
    doc_.children.insert(doc_.children.end(), frame.children.begin(), frame.children.end());
    if (!node.is_array) {
      // Moved in once, at their final size: appended without the ordered object's linear search.
      auto& members = static_cast<Json::object_t::Container&>(frame.value->get_ref<Json::object_t&>());
      members.reserve(frame.members.size());
      for (auto& [key, value] : frame.members) members.emplace_back(std::move(key), std::move(value));
      frame.members.clear();
      const bool indexed = node.count > JsonDocument::kIndexedObject;
      for (std::size_t i = 0; i < members.size(); ++i) {
        doc_.nodes[frame.children[i]].key_text = &members[i].first;
        if (indexed) doc_.members.emplace(JsonDocument::member_key(frame.node, members[i].first), frame.children[i]);
      }
    }
    return true;
  }

  JsonDocument& doc_;
  const Cursor& cursor_;
  const std::string& text_;
  std::vector<Frame> stack_;  // stack_[0 .. depth_) are open
  std::size_t depth_ = 0;
  std::string key_;          // the key just read
  std::uint32_t member_ = 0;  // its position node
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
      : p_(text.data()), end_(text.data() + text.size()), line_start_(text.data()), counted_(text.data()),
        cursor_(cursor), builder_(builder) {}

  // False: not read (the builder may hold part of the document).
  bool read() {
    skip_space();
    if (!value(0)) return false;
    skip_space();
    return p_ == end_;
  }

 private:
  // The cursor at `consumed`, the characters before it read.
  void at(const char* consumed) {
    for (; counted_ < consumed; ++counted_)
      if (*counted_ == '\n') {
        ++line_;
        line_start_ = counted_ + 1;
      }
    cursor_.line = line_;
    cursor_.column = static_cast<int>(consumed - line_start_) + 1;
  }
  void skip_space() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  bool value(int depth) {
    if (p_ == end_) return false;
    switch (*p_) {
      case '{': return object(depth);
      case '[': return array(depth);
      case '"': {
        std::string s;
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
      std::string key;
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
  // A string at its opening quote, without \u escapes or non-ASCII characters, into `out` (empty).
  bool string(std::string& out) {
    const char* const begin = ++p_;
    while (p_ < end_ && kPlain[static_cast<unsigned char>(*p_)]) ++p_;
    out.append(begin, p_);
    while (p_ < end_ && *p_ != '"') {
      const unsigned char c = static_cast<unsigned char>(*p_++);
      if (c < 0x20 || c >= 0x80) return false;
      if (c != '\\') {
        out += static_cast<char>(c);
        continue;
      }
      if (p_ == end_) return false;
      switch (*p_++) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        default: return false;
      }
    }
    if (p_ == end_) return false;
    ++p_;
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

  const char* p_;
  const char* const end_;
  int line_ = 1;
  const char* line_start_;
  const char* counted_;  // the newlines before it are counted
  Cursor& cursor_;
  PositionedBuilder& builder_;
  const std::string empty_;
};

}  // namespace

std::shared_ptr<const JsonDocument> parse_json_text(const std::string& text, const std::string& file) {
  auto doc = std::make_shared<JsonDocument>();
  doc->file = file;
  try {
    Cursor cursor;
    PositionedBuilder builder(*doc, cursor, text);
    if (QuickReader(text, cursor, builder).read()) return doc;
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
  CountingIterator first(text.data(), &cursor);
  CountingIterator last(text.data() + text.size(), &cursor);
  Json::sax_parse(first, last, &builder);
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
