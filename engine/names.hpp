// The letters of a $NAME (docs/diagram-format.md#1-a-diagram-file): [A-Za-z_] first, then [A-Za-z0-9_]. Scanned by hand
// where names are found in text: libstdc++'s std::regex recurses once per character it matches,
// so a long string overflows the stack.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace blockrun {

inline bool is_name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
inline bool is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9'); }

// A block's (or a metric's) name: one or more letters, digits and _.
inline bool is_block_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!is_name_char(c)) return false;
  return true;
}

// What was probably meant by a name that is not one: each other character made _.
inline std::string as_block_name(std::string_view name) {
  std::string fixed(name);
  for (char& c : fixed)
    if (!is_name_char(c)) c = '_';
  return fixed;
}

// The most bytes file_name_of keeps: file systems take 255, and a suffix (".svg") is added.
inline constexpr std::size_t kMaxFileNameBytes = 200;

// A name that may say anything (a diagram's `name`, a sweep file's stem) as one file name, never a
// path (docs/diagram-format.md#what-a-diagram-reads-and-writes): '/', '\\' and control characters
// (NUL included) become _, the name is cut to kMaxFileNameBytes at the start of a UTF-8
// character, and a name of nothing or only dots ("", ".", "..", "...") is "_".
inline std::string file_name_of(std::string_view name) {
  std::string file;
  file.reserve(name.size());
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    file += (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) ? '_' : c;
  }
  if (file.size() > kMaxFileNameBytes) {
    std::size_t cut = kMaxFileNameBytes;
    while (cut > 0 && (static_cast<unsigned char>(file[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
    file.resize(cut);
  }
  if (file.find_first_not_of('.') == std::string::npos) file = "_";
  return file;
}

}  // namespace blockrun
