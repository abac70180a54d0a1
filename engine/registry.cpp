#include "engine/registry.hpp"

#include <algorithm>
#include <cctype>

namespace blockrun {

namespace {
// A name as people vary it: lower case, without spaces, '-' and '_' ("Zero-Order Hold" and
// "ZeroOrderHold" are one).
std::string folded(const std::string& name) {
  std::string out;
  for (char c : name)
    if (c != ' ' && c != '-' && c != '_') out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Quoted unless it is a plain word: 'Transfer Fcn', but FUNCTION.
std::string shown(const std::string& name) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
  return plain ? name : "'" + name + "'";
}
}  // namespace

std::string ForeignName::hint() const {
  const std::string theirs = tool + "'s " + shown(name);
  if (type.empty()) return theirs + " has no equivalent in blockrun" + (note.empty() ? "" : ": " + note);
  return theirs + " is blockrun's " + type + (note.empty() ? "" : ", " + note);
}

const ParamSpec* BlockInfo::find_param(std::string_view name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> BlockInfo::param_names() const {
  std::vector<std::string> names;
  for (const auto& p : params) names.push_back(p.name);
  return names;
}

void Registry::add(BlockInfo info) {
  if (find(info.type)) throw Error("block type '" + info.type + "' is registered twice");
  if (!info.make && info.role == StructureRole::None)
    throw Error("block type '" + info.type + "' has no factory");
  index_.insert(info.type, infos_.size());
  infos_.push_back(std::move(info));
}

const BlockInfo* Registry::find(const std::string& type) const {
  const std::optional<std::size_t> at = index_.find(type);
  return at ? &infos_[*at] : nullptr;
}

const BlockInfo& Registry::get(const std::string& type) const {
  if (const BlockInfo* info = find(type)) return *info;
  throw Error("unknown block type '" + type + "'", {}, unknown_type_hint(type));
}

void Registry::add_alias_hint(std::string tool, std::string name, std::string type, std::string note) {
  if (tool.empty() || name.empty()) throw Error("an alias hint needs the tool and the name");
  if (find(name)) throw Error("'" + name + "' is a block type, not another tool's name for one");
  for (const ForeignName& alias : aliases_)
    if (alias.name == name && alias.tool == tool) throw Error(tool + "'s '" + name + "' is given twice");
  aliases_.push_back({std::move(tool), std::move(name), std::move(type), std::move(note)});
}

std::string Registry::unknown_type_hint(const std::string& type) const {
  // An alias naming a type this registry lacks (a program that added only some families) says nothing.
  const auto usable = [&](const ForeignName& alias) { return alias.type.empty() || find(alias.type); };
  for (const ForeignName& alias : aliases_)
    if (alias.name == type && usable(alias)) return alias.hint();
  const std::string key = folded(type);
  for (const ForeignName& alias : aliases_)
    if (folded(alias.name) == key && usable(alias)) return alias.hint();
  return did_you_mean(type, types());
}

void Registry::add_definitions(DefinitionSection section) {
  if (section.key.empty() || section.entry.empty()) throw Error("a definition section needs its key and what one entry is");
  if (find_definitions(section.key)) throw Error("the definition section '" + section.key + "' is added twice");
  sections_.push_back(std::move(section));
}

const DefinitionSection* Registry::find_definitions(std::string_view key) const {
  for (const DefinitionSection& s : sections_)
    if (s.key == key) return &s;
  return nullptr;
}

std::vector<std::string> Registry::types() const {
  std::vector<std::string> names;
  for (const auto& info : infos_) names.push_back(info.type);
  return names;
}

}  // namespace blockrun
