// JSON files with the line and column of every value, so that a refusal can say where.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/error.hpp"
#include "engine/params.hpp"

namespace blockrun {

// Arrays and objects nested deeper than this are refused while parsing (a diagram needs a
// handful of levels; the limit keeps a hostile file of brackets from costing more than its bytes).
inline constexpr int kMaxJsonDepth = 256;

// What a value of a parsed document is.
enum class JsonKind : std::uint8_t { Null, Boolean, Integer, Unsigned, Float, String, Array, Object };

// A parsed JSON file held in its own compact form, read in place: one node per value, with where
// it is written, its kind and its scalar (a string's characters in one pool), and no tree of
// nlohmann values, whose allocations were most of the cost of loading a large diagram. `json`
// makes an nlohmann value of any part of it, for what reads a small part (a block's params) or a
// small file as JSON.
struct JsonDocument {
  std::string file;  // as given (for messages)

  // The location of a JSON pointer ("/blocks/2/params/gain"): where the value (or its key) is,
  // or where its nearest ancestor that exists is.
  Where where(const std::string& pointer) const;

  // One value. A container's children are nodes children[first() .. first() + count()), in the
  // order written; a member's node also holds its key, and starts where the key ends. Objects of
  // more than kIndexedObject members have their keys in `members` too, so that finding one stays
  // constant time. 20 bytes: a diagram of 100,000 blocks has about a million of them, and at 32
  // its table was too large for the allocator to keep between one load and the next.
  struct Node {
    std::uint32_t offset = 0;      // where it starts in the text, in bytes (position() gives its line and column)
    std::uint32_t key_offset = 0;  // a member's key, in `strings`
    std::uint32_t key_length : 28 = 0;  // 0: no key (an element, the root) or the empty key
    std::uint32_t kind : 4 = 0;         // a JsonKind
    // A container's first child (in `children`) and count; a string's offset (in `strings`) and
    // length; a number's or a boolean's 8 bytes.
    std::uint32_t low = 0, high = 0;

    JsonKind value_kind() const { return static_cast<JsonKind>(kind); }
    bool is_array() const { return value_kind() == JsonKind::Array; }
    bool is_object() const { return value_kind() == JsonKind::Object; }
    bool is_container() const { return is_array() || is_object(); }
    std::uint32_t first() const { return low; }
    std::uint32_t count() const { return high; }
    bool boolean() const { return low != 0; }
    std::int64_t integer() const { return scalar<std::int64_t>(); }
    std::uint64_t unsigned_integer() const { return scalar<std::uint64_t>(); }
    double number() const { return scalar<double>(); }
    template <class T>
    void set_scalar(T value) {
      static_assert(sizeof(T) == 8);
      std::uint64_t bits;
      std::memcpy(&bits, &value, 8);
      low = static_cast<std::uint32_t>(bits);
      high = static_cast<std::uint32_t>(bits >> 32);
    }

   private:
    template <class T>
    T scalar() const {
      const std::uint64_t bits = low | (std::uint64_t{high} << 32);
      T value;
      std::memcpy(&value, &bits, 8);
      return value;
    }
  };
  static constexpr std::uint32_t kIndexedObject = 16;
  std::vector<Node> nodes;                 // nodes[0] is the root
  std::vector<std::uint32_t> children;     // every container's children, container by container
  // Every string's and key's characters: the text as written, then those that had escapes,
  // unescaped.
  std::string strings;
  std::unordered_map<std::string, std::uint32_t> members;  // member_key(node, key) -> node, big objects only
  static std::string member_key(std::uint32_t node, std::string_view key);

  // Where each line of the text starts: line_starts[k] is the offset of line k + 1.
  std::vector<std::uint32_t> line_starts;
  // The line and column (both 1-based, the column in bytes) of an offset in the text, and of a node.
  std::pair<int, int> position_of_offset(std::uint32_t offset) const;
  std::pair<int, int> position(std::uint32_t node) const { return position_of_offset(nodes[node].offset); }

  // A node that is not in the document (a value built in memory, or one that is absent).
  static constexpr std::uint32_t kNoNode = 0xFFFFFFFFu;

  JsonKind kind(std::uint32_t node) const { return nodes[node].value_kind(); }
  // A member's key ("" for an element or the root).
  std::string_view key(std::uint32_t node) const {
    const Node& n = nodes[node];
    return std::string_view(strings.data() + n.key_offset, n.key_length);  // (the parser checked both)
  }
  // A string's characters (a node of another kind has none).
  std::string_view string(std::uint32_t node) const {
    const Node& n = nodes[node];
    return n.value_kind() == JsonKind::String ? std::string_view(strings.data() + n.first(), n.count()) : std::string_view();
  }
  // The value of a node as nlohmann's JSON (the whole document by default); an object's members in
  // the order written. Null for kNoNode.
  Json json(std::uint32_t node = 0) const;
  // The same leaving out some of an object's members (a Subsystem's inline diagram, read in place).
  Json json_without(std::uint32_t node, std::initializer_list<std::string_view> keys) const;

  // The child of a container: an array's element by index, an object's member by key.
  std::optional<std::uint32_t> child(std::uint32_t node, std::string_view token) const;
  // Where the value of a node is written (the file alone for kNoNode): what `where(pointer)`
  // gives, without building and walking a pointer, for the loader's hot paths.
  Where where_of(std::uint32_t node) const;
  // The node `keys` lead to from `node`, one member (or element) per key, or kNoNode if one of
  // them is not there.
  std::uint32_t descendant(std::uint32_t node, std::initializer_list<std::string_view> keys) const {
    for (std::string_view key : keys) node = child(node, key).value_or(kNoNode);
    return node;
  }
  // A container's element or member by position (in the order written), or kNoNode.
  std::uint32_t element(std::uint32_t node, std::size_t index) const {
    if (node >= nodes.size() || !nodes[node].is_container() || index >= nodes[node].count()) return kNoNode;
    return children[nodes[node].first() + index];
  }
  // How many children a container has (0 for a scalar or kNoNode).
  std::size_t size(std::uint32_t node) const {
    return node < nodes.size() && nodes[node].is_container() ? nodes[node].count() : 0;
  }
};

// Parses a file. Refuses a missing file, malformed JSON (with line and column), duplicate keys
// and nesting deeper than kMaxJsonDepth.
std::shared_ptr<const JsonDocument> parse_json_file(const std::string& path);
std::shared_ptr<const JsonDocument> parse_json_text(const std::string& text, const std::string& file);
// The same through nlohmann's reader alone: parse_json_text's quick reader hands it every text it
// does not take (any malformed one among them), so that refusals say what they always have. Public
// for the test that both readers build the same document.
std::shared_ptr<const JsonDocument> parse_json_text_by_nlohmann(const std::string& text, const std::string& file);

// "/blocks/2" + "params" -> "/blocks/2/params" (escaping ~ and /).
std::string pointer_join(const std::string& pointer, const std::string& key);
std::string pointer_join(const std::string& pointer, std::size_t index);

}  // namespace blockrun
