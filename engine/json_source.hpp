// JSON files with the line and column of every value, so that a refusal can say where.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "engine/error.hpp"
#include "engine/params.hpp"

namespace blockrun {

struct JsonDocument {
  Json root;
  std::string file;  // as given (for messages)
  // JSON pointer ("/blocks/2/params/gain") -> (line, column) where the value (or its key) is.
  std::map<std::string, std::pair<int, int>> positions;

  // The location of a pointer, or of its nearest ancestor that has one.
  Where where(const std::string& pointer) const;
};

// Parses a file. Refuses a missing file, malformed JSON (with line and column) and duplicate keys.
std::shared_ptr<const JsonDocument> parse_json_file(const std::string& path);
std::shared_ptr<const JsonDocument> parse_json_text(const std::string& text, const std::string& file);

// "/blocks/2" + "params" -> "/blocks/2/params" (escaping ~ and /).
std::string pointer_join(const std::string& pointer, const std::string& key);
std::string pointer_join(const std::string& pointer, std::size_t index);

}  // namespace blockrun
