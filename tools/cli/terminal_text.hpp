// Text from a diagram (its name, a value quoted in a message) as blockrun prints it on a terminal:
// a control character, which a JSON string may hold as \u001b, would otherwise reach the terminal
// as a command of its own (an escape sequence that recolours, moves the cursor or retitles the
// window). Each becomes \xHH; line breaks and tabs, which messages use, stay.
#pragma once

#include <string>
#include <string_view>

namespace blockrun::cli {

inline std::string terminal_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\n' && c != '\t') || byte == 0x7f) {
      static const char digits[] = "0123456789abcdef";
      out += "\\x";
      out += digits[byte >> 4];
      out += digits[byte & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace blockrun::cli
