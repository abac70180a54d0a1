// JSON files with the line and column of every value, so that a refusal can say where.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/error.hpp"
#include "engine/params.hpp"

namespace blockrun {

// Arrays and objects nested deeper than this are refused while parsing (a diagram needs a
// handful of levels; the limit keeps a hostile file of brackets from costing more than its bytes).
inline constexpr int kMaxJsonDepth = 256;

struct JsonDocument {
  Json root;
  std::string file;  // as given (for messages)

  JsonDocument() = default;
  JsonDocument(const JsonDocument&) = default;
  JsonDocument(JsonDocument&&) = default;
  JsonDocument& operator=(const JsonDocument&) = default;
  JsonDocument& operator=(JsonDocument&&) = default;
  // Frees the values bottom-up, each where it is: nlohmann's own destructor moves every value of
  // a large document through a stack of its own first.
  ~JsonDocument();

  // The location of a JSON pointer ("/blocks/2/params/gain"): where the value (or its key) is,
  // or where its nearest ancestor that exists is.
  Where where(const std::string& pointer) const;

  // Where each value starts: one node per value (so memory is linear in the file, whatever its
  // depth). A container's children are nodes children[first .. first + count), in the order
  // written; a member's node also holds its key. Objects of more than kIndexedObject members
  // have their keys in `members` too, so that finding one stays constant time.
  // 24 bytes: a diagram of 100,000 blocks has about a million of them.
  struct Node {
    int line = 0;
    int column = 0;
    std::uint32_t first = 0;  // into children
    std::uint32_t count : 31 = 0;
    std::uint32_t is_array : 1 = 0;
    const std::string* key_text = nullptr;  // a member's key (in root, which owns it)
    std::string_view key() const { return key_text ? std::string_view(*key_text) : std::string_view(); }
  };
  static constexpr std::uint32_t kIndexedObject = 16;
  std::vector<Node> nodes;                 // nodes[0] is the root
  std::vector<std::uint32_t> children;     // every container's children, container by container
  std::unordered_map<std::string, std::uint32_t> members;  // member_key(node, key) -> node, big objects only
  static std::string member_key(std::uint32_t node, std::string_view key);
  // The child of a container: an array's element by index, an object's member by key.
  std::optional<std::uint32_t> child(std::uint32_t node, std::string_view token) const;

  // A node that is not in the document (a value built in memory, or one that is absent).
  static constexpr std::uint32_t kNoNode = 0xFFFFFFFFu;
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
    if (node >= nodes.size() || index >= nodes[node].count) return kNoNode;
    return children[nodes[node].first + index];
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
