#include "engine/sort.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <string>

namespace blockrun {

namespace {

// Called with the blocks that Kahn's algorithm could not place: walks back along feedthrough
// inputs among them until a block repeats, and refuses the loop it found.
[[noreturn]] void refuse_loop(const FlatDiagram& diagram, const std::vector<int>& waiting) {
  const auto& blocks = diagram.blocks;
  const int n = static_cast<int>(blocks.size());
  int b = 0;
  while (waiting[b] == 0) ++b;
  std::vector<int> walk;
  std::vector<int> seen_at(n, -1);
  while (seen_at[b] < 0) {
    seen_at[b] = static_cast<int>(walk.size());
    walk.push_back(b);
    for (int i = 0; i < blocks[b].block->input_count(); ++i) {
      const int src = blocks[b].sources[i].first;
      if (blocks[b].block->input_port(i).feedthrough && waiting[src] > 0) {
        b = src;
        break;
      }
    }
  }
  std::vector<int> loop(walk.begin() + seen_at[b], walk.end());
  std::reverse(loop.begin(), loop.end());
  std::vector<std::string> names;
  for (int x : loop) names.push_back(blocks[x].path);
  names.push_back(blocks[loop.front()].path);
  throw Error("algebraic loop: " + join(names, " -> ") + " (every block in it feeds the next directly)",
              blocks[loop.front()].where, "break it with a UnitDelay or a forward-Euler DiscreteIntegrator");
}

}  // namespace

std::vector<int> sort_by_feedthrough(const FlatDiagram& diagram) {
  const auto& blocks = diagram.blocks;
  const int n = static_cast<int>(blocks.size());
  std::vector<int> waiting(n, 0);
  std::vector<std::vector<int>> consumers(n);
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < blocks[b].block->input_count(); ++i) {
      if (!blocks[b].block->input_port(i).feedthrough) continue;
      consumers[blocks[b].sources[i].first].push_back(b);
      ++waiting[b];
    }
  }
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;  // listing order first
  for (int b = 0; b < n; ++b)
    if (waiting[b] == 0) ready.push(b);
  std::vector<int> order;
  order.reserve(n);
  while (!ready.empty()) {
    const int b = ready.top();
    ready.pop();
    order.push_back(b);
    for (int c : consumers[b])
      if (--waiting[c] == 0) ready.push(c);
  }
  if (static_cast<int>(order.size()) != n) refuse_loop(diagram, waiting);
  return order;
}

}  // namespace blockrun
