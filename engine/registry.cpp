#include "engine/registry.hpp"

namespace blockrun {

const ParamSpec* BlockInfo::find_param(const std::string& name) const {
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
  infos_.push_back(std::move(info));
}

const BlockInfo* Registry::find(const std::string& type) const {
  for (const auto& info : infos_)
    if (info.type == type) return &info;
  return nullptr;
}

const BlockInfo& Registry::get(const std::string& type) const {
  if (const BlockInfo* info = find(type)) return *info;
  throw Error("unknown block type '" + type + "'", {}, did_you_mean(type, types()));
}

std::vector<std::string> Registry::types() const {
  std::vector<std::string> names;
  for (const auto& info : infos_) names.push_back(info.type);
  return names;
}

}  // namespace blockrun
