// The letters of a $NAME (docs/diagram-format.md#1-a-diagram-file): [A-Za-z_] first, then [A-Za-z0-9_]. Scanned by hand
// where names are found in text: libstdc++'s std::regex recurses once per character it matches,
// so a long string overflows the stack.
#pragma once

namespace blockrun {

inline bool is_name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
inline bool is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9'); }

}  // namespace blockrun
