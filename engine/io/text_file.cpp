#include "engine/io/text_file.hpp"

#include <cerrno>
#include <fstream>

#include "engine/error.hpp"

namespace blockrun {

void write_text_file(const std::filesystem::path& file, const std::string& text, const std::string& what) {
  std::ofstream out(file, std::ios::binary);
  if (out) out << text;
  if (out) out.flush();
  if (!out) throw write_failure(file.string(), what, errno);
}

}  // namespace blockrun
