#include "engine/describe.hpp"

#include <map>
#include <sstream>

namespace blockrun {

namespace {

std::string wrap(const std::string& text, std::size_t width, const std::string& indent) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

std::string kind_text(const ParamSpec& p) {
  if (p.kind == ParamKind::Choice) return join(p.choices, " | ");
  std::string kind = p.kind == ParamKind::Definition ? p.entry : to_string(p.kind);
  if (p.allow_inf) kind += ", inf allowed";
  return kind;
}

}  // namespace

std::string list_blocks(const Registry& registry) {
  std::map<std::string, std::vector<const BlockInfo*>> families;
  std::vector<std::string> order;
  for (const auto& info : registry.all()) {
    if (!families.count(info.family)) order.push_back(info.family);
    families[info.family].push_back(&info);
  }
  std::string out;
  for (const auto& family : order) {
    out += family + ":\n";
    for (const BlockInfo* info : families[family]) {
      std::string first = info->doc.substr(0, info->doc.find(". ") == std::string::npos ? info->doc.size()
                                                                                       : info->doc.find(". ") + 1);
      if (first.size() > 90) first.replace(87, std::string::npos, "...");
      std::string name = "  " + info->type;
      name.resize(std::max<std::size_t>(name.size() + 1, 24), ' ');
      out += name + first + "\n";
    }
  }
  out += "\n`blockrun --describe TYPE` for a block's ports and parameters.\n";
  return out;
}

std::string describe_block(const BlockInfo& info) {
  std::string out = info.type + " (" + info.family + ")\n\n" + wrap(info.doc, 88, "  ") + "\n";
  auto ports = [&](const char* title, const std::vector<PortDoc>& list) {
    out += std::string(title) + ":\n";
    if (list.empty()) out += "  (none)\n";
    for (const auto& p : list) out += "  " + p.name + "  " + p.doc + "\n";
  };
  ports("Inputs", info.inputs);
  ports("Outputs", info.outputs);
  out += "Parameters:\n";
  if (info.params.empty()) out += "  (none)\n";
  for (const auto& p : info.params) {
    std::string head = "  " + p.name + " (" + kind_text(p) + ")";
    if (p.default_value) head += ", default " + p.default_value->dump();
    else if (p.optional) head += ", optional";
    else head += ", required";
    out += head + "\n" + wrap(p.doc, 84, "      ");
  }
  return out;
}

}  // namespace blockrun
