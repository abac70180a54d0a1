// Large generated diagrams for the load + compile benchmark, which checks that loading and
// compiling take time linear in the diagram's size (benchmarks/README.md). Two shapes, both on
// 3-vectors:
//  - chain: (Gain, Sum, UnitDelay) triples, each Sum adding its Gain's output to the previous
//    triple's delayed signal, listed from the last triple to the first (the worst order for a
//    pass that walks the listing until nothing changes);
//  - random: a random DAG of Sum / Gain / UnitDelay blocks (each input from an earlier block),
//    40 of them being small subsystems (Inport -> Gain -> Sum -> Outport, with a UnitDelay),
//    listed in a shuffled order.
#pragma once

#include <algorithm>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

namespace blockrun::bench {

inline nlohmann::json diagram_of(nlohmann::json blocks, nlohmann::json links, const std::string& name) {
  return {{"blockrun", 1},
          {"name", name},
          {"simulation", {{"dt", 0.001}, {"t_final", 0}}},
          {"blocks", std::move(blocks)},
          {"links", std::move(links)}};
}

inline nlohmann::json vector3(double v) { return nlohmann::json::array({v, v, v}); }

// About `blocks` blocks: a Constant, then blocks/3 triples.
inline std::string chain_diagram(int blocks) {
  using nlohmann::json;
  const int triples = std::max(1, (blocks - 1) / 3);
  json list = json::array();
  json links = json::array();
  for (int i = triples - 1; i >= 0; --i) {
    const std::string g = "g" + std::to_string(i), s = "s" + std::to_string(i), d = "d" + std::to_string(i);
    const std::string previous = i == 0 ? "src" : "d" + std::to_string(i - 1);
    list.push_back({{"name", d}, {"type", "UnitDelay"}, {"params", {{"initial", 0}}}});
    list.push_back({{"name", s}, {"type", "Sum"}, {"params", {{"signs", "+-"}}}});
    list.push_back({{"name", g}, {"type", "Gain"}, {"params", {{"gain", 0.5}}}});
    links.push_back({{"from", previous}, {"to", json::array({g, s + ".in2"})}});
    links.push_back({{"from", g}, {"to", s + ".in1"}});
    links.push_back({{"from", s}, {"to", d}});
  }
  list.push_back({{"name", "src"}, {"type", "Constant"}, {"params", {{"value", vector3(1)}}}});
  return diagram_of(std::move(list), std::move(links), "chain").dump();
}

inline nlohmann::json small_subsystem() {
  using nlohmann::json;
  json blocks = json::array({
      {{"name", "u"}, {"type", "Inport"}},
      {{"name", "k"}, {"type", "Gain"}, {"params", {{"gain", 2}}}},
      {{"name", "d"}, {"type", "UnitDelay"}, {"params", {{"initial", vector3(0)}}}},
      {{"name", "s"}, {"type", "Sum"}, {"params", {{"signs", "++"}}}},
      {{"name", "y"}, {"type", "Outport"}},
  });
  json links = json::array({
      {{"from", "u"}, {"to", json::array({"k", "d"})}},
      {{"from", "k"}, {"to", "s.in1"}},
      {{"from", "d"}, {"to", "s.in2"}},
      {{"from", "s"}, {"to", "y"}},
  });
  return {{"blockrun", 1}, {"name", "sub"}, {"blocks", blocks}, {"links", links}};
}

// About `blocks` flat blocks (a subsystem counts as its 3 real blocks), with a fixed seed.
inline std::string random_diagram(int blocks, unsigned seed = 1) {
  using nlohmann::json;
  std::mt19937 rng(seed);
  const int subsystems = std::min(40, blocks / 10);
  const int count = std::max(2, blocks - 2 * subsystems);  // nodes: each subsystem is one node
  std::vector<int> subsystem_at(count, 0);
  for (int i = 0; i < subsystems; ++i) subsystem_at[1 + (i * (count - 1)) / std::max(1, subsystems)] = 1;
  json list = json::array();
  json links = json::array();
  auto pick = [&](int i) { return std::uniform_int_distribution<int>(std::max(0, i - 50), i - 1)(rng); };
  auto name = [](int i) { return "b" + std::to_string(i); };
  list.push_back({{"name", name(0)}, {"type", "Constant"}, {"params", {{"value", vector3(1)}}}});
  for (int i = 1; i < count; ++i) {
    if (subsystem_at[i]) {
      list.push_back({{"name", name(i)}, {"type", "Subsystem"}, {"params", {{"diagram", small_subsystem()}}}});
      links.push_back({{"from", name(pick(i))}, {"to", name(i)}});
      continue;
    }
    switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
      case 0:
        list.push_back({{"name", name(i)}, {"type", "Sum"}, {"params", {{"signs", "+-"}}}});
        links.push_back({{"from", name(pick(i))}, {"to", name(i) + ".in1"}});
        links.push_back({{"from", name(pick(i))}, {"to", name(i) + ".in2"}});
        break;
      case 1:
        list.push_back({{"name", name(i)}, {"type", "Gain"}, {"params", {{"gain", 0.5}}}});
        links.push_back({{"from", name(pick(i))}, {"to", name(i)}});
        break;
      default:
        list.push_back({{"name", name(i)}, {"type", "UnitDelay"}, {"params", {{"initial", 0}}}});
        links.push_back({{"from", name(pick(i))}, {"to", name(i)}});
        break;
    }
  }
  std::shuffle(list.begin(), list.end(), rng);
  std::shuffle(links.begin(), links.end(), rng);
  return diagram_of(std::move(list), std::move(links), "random_dag").dump();
}

}  // namespace blockrun::bench
