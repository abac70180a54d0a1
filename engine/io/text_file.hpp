// A whole text file written at once, for the JSON files blockrun writes (op.json, linearize's
// model): a failure is a run failure naming the file, what it held and why
// (docs/diagram-format.md#6-running-blockrun).
#pragma once

#include <filesystem>
#include <string>

namespace blockrun {

// Writes `text` to `file` (replacing it); throws write_failure(file, what, errno) if it cannot.
void write_text_file(const std::filesystem::path& file, const std::string& text, const std::string& what);

}  // namespace blockrun
