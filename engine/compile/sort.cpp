#include "engine/compile/sort.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <string>

namespace blockrun {

namespace {

// The sort sees units: a block, or an enabled subsystem (FlatGroup) taken whole, so that its
// blocks stay consecutive (its gate first, then its own units sorted among themselves). A unit
// belongs to one scope: the top level (-1) or the group directly around it. Unit u < n is block u;
// u >= n is group u - n.
class Sorter {
 public:
  Sorter(const FlatDiagram& diagram, std::vector<AlgebraicLoop>* loops)
      : diagram_(diagram), blocks_(diagram.blocks), groups_(diagram.groups), n_(static_cast<int>(blocks_.size())), loops_(loops) {
    const int g_count = static_cast<int>(groups_.size());
    group_of_.assign(n_, -1);
    depth_.assign(g_count, 1);
    for (int g = 0; g < g_count; ++g) {  // enclosing groups first, so the innermost one wins
      if (groups_[g].parent >= 0) depth_[g] = depth_[groups_[g].parent] + 1;
      for (int b = groups_[g].gate; b < groups_[g].end; ++b) group_of_[b] = g;
    }
    for (int g = 0; g < g_count; ++g) refuse_own_enable(g);
    waiting_.assign(n_ + g_count, 0);
    members_.resize(g_count + 1);
    std::vector<std::pair<int, int>> edges;  // (source unit, consumer unit), one per feedthrough input
    for (int b = 0; b < n_; ++b) {
      for (int i = 0; i < blocks_[b].block->input_count(); ++i) {
        if (!blocks_[b].block->input_port(i).feedthrough) continue;
        const int src = blocks_[b].sources[i].first;
        const int scope = common_scope(group_of_[src], group_of_[b]);
        edges.emplace_back(unit_in(src, scope), unit_in(b, scope));
      }
    }
    unit_of_.resize(n_ + g_count);
    for (int u = 0; u < n_ + g_count; ++u) unit_of_[u] = u;
    loop_at_.assign(n_, -1);
    if (loops) find_loops(edges, *loops);
    for (int b = 0; b < n_; ++b)
      if (b != gate_of(group_of_[b]) && unit_of_[b] == b) members_[group_of_[b] + 1].push_back(b);
    for (int g = 0; g < g_count; ++g) members_[groups_[g].parent + 1].push_back(n_ + g);
    for (auto& [from, to] : edges) {
      from = unit_of_[from];
      to = unit_of_[to];
      if (from == to && from < n_ && loop_at_[from] >= 0) from = -1;  // inside a solved loop: no edge
    }
    // Each unit's consumers in two lists rather than a list per unit: counted, then placed.
    consumer_start_.assign(n_ + g_count + 1, 0);
    for (const auto& [from, to] : edges)
      if (from >= 0) ++consumer_start_[from + 1];
    for (std::size_t u = 1; u < consumer_start_.size(); ++u) consumer_start_[u] += consumer_start_[u - 1];
    consumers_.resize(consumer_start_.back());
    std::vector<int> placed(consumer_start_.begin(), consumer_start_.end() - 1);
    for (const auto& [from, to] : edges) {
      if (from < 0) continue;
      consumers_[placed[from]++] = to;
      ++waiting_[to];
    }
  }

  std::vector<int> run() {
    std::vector<int> order;
    order.reserve(n_);
    sort_scope(-1, order);
    return order;
  }

 private:
  int gate_of(int g) const { return g < 0 ? -1 : groups_[g].gate; }
  int parent_of(int g) const { return groups_[g].parent; }
  int depth_of(int g) const { return g < 0 ? 0 : depth_[g]; }

  // The deepest scope holding both groups' blocks.
  int common_scope(int a, int b) const {
    while (a != b) {
      if (depth_of(a) >= depth_of(b)) a = parent_of(a);
      else b = parent_of(b);
    }
    return a;
  }
  // Block b's unit in `scope` (which holds it): b, or the group directly inside scope around it.
  int unit_in(int b, int scope) const {
    int g = group_of_[b];
    if (g == scope) return b;
    while (parent_of(g) != scope) g = parent_of(g);
    return n_ + g;
  }
  bool inside(int b, int g) const { return g < 0 || (b >= groups_[g].gate && b < groups_[g].end); }
  // Listing order among the units of a scope: a group sorts where its gate is listed.
  int key(int u) const { return u < n_ ? u : groups_[u - n_].gate; }
  std::string name(int u) const {
    return u < n_ ? blocks_[u].path : blocks_[gate_of(u - n_)].path + " (an enabled subsystem, run as one block)";
  }
  const Where& where(int u) const { return blocks_[u < n_ ? u : gate_of(u - n_)].where(); }

  // The enable port is direct feedthrough to everything inside: fed from the subsystem's own
  // outputs, with nothing outside between, it waits on itself.
  void refuse_own_enable(int g) const {
    const int src = blocks_[groups_[g].gate].sources[0].first;
    if (!inside(src, g)) return;
    throw Error("algebraic loop: the enable port of '" + blocks_[groups_[g].gate].path + "' is fed by '" +
                    blocks_[src].path + "', an output of the same enabled subsystem",
                blocks_[groups_[g].gate].where(),
                "an enabled subsystem runs as one block after its enable signal: feed it back through a UnitDelay");
  }

  void sort_scope(int scope, std::vector<int>& order) {
    std::priority_queue<int, std::vector<int>, std::greater<int>> ready;  // keys: listing order first
    const std::vector<int>& members = members_[scope + 1];
    for (int u : members)
      if (waiting_[u] == 0) ready.push(key(u));
    std::size_t placed = 0;
    while (!ready.empty()) {
      const int k = ready.top();
      ready.pop();
      const int g = group_of_[k];
      const int u = g >= 0 && k == gate_of(g) ? n_ + g : k;
      ++placed;
      if (u < n_ && loop_at_[u] >= 0) {
        for (int b : (*loops_)[loop_at_[u]].blocks) order.push_back(b);
      } else if (u < n_) {
        order.push_back(u);
      } else {
        order.push_back(gate_of(u - n_));
        sort_scope(u - n_, order);
      }
      for (int c = consumer_start_[u]; c < consumer_start_[u + 1]; ++c)
        if (--waiting_[consumers_[c]] == 0) ready.push(key(consumers_[c]));
    }
    if (placed != members.size()) refuse_loop(scope);
  }

  // Solved loops (docs/diagram-format.md#algebraic-loops): each strongly connected set of units
  // joined by feedthrough edges (one unit with an edge to itself included) becomes one unit, its
  // first block in listing order, and is cut (cut_loop). A loop through a subsystem taken whole is
  // refused: it runs once, as one block, after its inputs.
  void find_loops(const std::vector<std::pair<int, int>>& edges, std::vector<AlgebraicLoop>& loops) {
    std::vector<std::vector<int>> successors(n_ + groups_.size());
    std::vector<char> feeds_itself(successors.size(), 0);
    for (const auto& [from, to] : edges) {
      successors[from].push_back(to);
      if (from == to) feeds_itself[from] = 1;
    }
    for (const std::vector<int>& component : strongly_connected_components(successors)) {
      if (component.size() == 1 && !feeds_itself[component.front()]) continue;
      const auto through = std::find_if(component.begin(), component.end(), [&](int u) { return u >= n_; });
      if (through != component.end()) {
        std::vector<std::string> names;
        for (int u : component) names.push_back(name(u));
        throw Error("algebraic loop through '" + blocks_[gate_of(*through - n_)].path +
                        "', an enabled or triggered subsystem run as one block: " + join(names, ", ") +
                        " feed each other directly, so it cannot be solved",
                    where(*through),
                    "the subsystem runs once, after its inputs: break the loop with a UnitDelay outside it");
      }
      loops.push_back(cut_loop(diagram_, component));
      for (int u : component) unit_of_[u] = component.front();
      loop_at_[component.front()] = static_cast<int>(loops.size()) - 1;
    }
  }

  // Called with the units of a scope that Kahn's algorithm could not place: walks back along
  // feedthrough inputs among them until a unit repeats, and refuses the loop it found.
  [[noreturn]] void refuse_loop(int scope) const {
    const std::vector<int>& members = members_[scope + 1];
    int u = *std::find_if(members.begin(), members.end(), [&](int m) { return waiting_[m] > 0; });
    std::vector<int> walk;
    std::vector<int> seen_at(waiting_.size(), -1);
    while (seen_at[u] < 0) {
      seen_at[u] = static_cast<int>(walk.size());
      walk.push_back(u);
      u = waiting_source(u, scope);
    }
    std::vector<int> loop(walk.begin() + seen_at[u], walk.end());
    std::reverse(loop.begin(), loop.end());
    std::vector<std::string> names;
    for (int x : loop) names.push_back(name(x));
    names.push_back(name(loop.front()));
    throw Error("algebraic loop: " + join(names, " -> ") + " (every block in it feeds the next directly)",
                where(loop.front()),
                "break it with a UnitDelay or a forward-Euler DiscreteIntegrator, or let the engine solve it by "
                "Newton's method: \"algebraic_loops\": \"solve\" in 'simulation'");
  }

  // A unit of the scope, not yet placed, that feeds unit u directly.
  int waiting_source(int u, int scope) const {
    const int first = u < n_ ? u : groups_[u - n_].gate, last = u < n_ ? u + 1 : groups_[u - n_].end;
    for (int b = first; b < last; ++b) {
      for (int i = 0; i < blocks_[b].block->input_count(); ++i) {
        const int src = blocks_[b].sources[i].first;
        if (!blocks_[b].block->input_port(i).feedthrough || !inside(src, scope) || (src >= first && src < last)) continue;
        const int s = unit_in(src, scope);
        if (waiting_[s] > 0) return s;
      }
    }
    return u;  // not reached: a unit left waiting has such a source
  }

  const FlatDiagram& diagram_;
  const std::vector<FlatBlock>& blocks_;
  const std::vector<FlatGroup>& groups_;
  const int n_;
  std::vector<AlgebraicLoop>* loops_;  // null: loops are refused
  std::vector<int> unit_of_;  // per unit: itself, or the unit of the solved loop it is in
  std::vector<int> loop_at_;  // per block: the solved loop (index into *loops_) that it stands for, or -1
  std::vector<int> group_of_;  // the innermost group around each block, or -1
  std::vector<int> depth_;     // a group's nesting depth, 1 for an outermost one
  std::vector<int> waiting_;   // per unit: the feedthrough inputs from units not placed yet
  std::vector<int> consumer_start_;  // unit u feeds consumers_[consumer_start_[u] .. consumer_start_[u + 1])
  std::vector<int> consumers_;       // one entry per feedthrough edge
  std::vector<std::vector<int>> members_;  // per scope (+1): its units
};

}  // namespace

std::vector<int> sort_by_feedthrough(const FlatDiagram& diagram, std::vector<AlgebraicLoop>* loops) {
  return Sorter(diagram, loops).run();
}

}  // namespace blockrun
