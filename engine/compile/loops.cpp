#include "engine/compile/loops.hpp"

#include <algorithm>
#include <functional>
#include <queue>

#include "engine/compile/program.hpp"

namespace blockrun {

std::vector<std::vector<int>> strongly_connected_components(const std::vector<std::vector<int>>& successors) {
  const int n = static_cast<int>(successors.size());
  std::vector<int> index(n, -1), low(n, 0), stack;
  std::vector<char> on_stack(n, 0);
  std::vector<std::vector<int>> components;
  int next_index = 0;
  struct Frame {
    int v;
    std::size_t edge;
  };
  std::vector<Frame> calls;
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    calls.push_back({root, 0});
    index[root] = low[root] = next_index++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!calls.empty()) {
      Frame& f = calls.back();
      if (f.edge < successors[f.v].size()) {
        const int w = successors[f.v][f.edge++];
        if (index[w] < 0) {
          index[w] = low[w] = next_index++;
          stack.push_back(w);
          on_stack[w] = 1;
          calls.push_back({w, 0});
        } else if (on_stack[w]) {
          low[f.v] = std::min(low[f.v], index[w]);
        }
        continue;
      }
      const int v = f.v;
      calls.pop_back();
      if (!calls.empty()) low[calls.back().v] = std::min(low[calls.back().v], low[v]);
      if (low[v] != index[v]) continue;
      std::vector<int> component;
      for (int w = -1; w != v;) {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        component.push_back(w);
      }
      std::sort(component.begin(), component.end());
      components.push_back(std::move(component));
    }
  }
  return components;
}

AlgebraicLoop cut_loop(const FlatDiagram& diagram, const std::vector<int>& members) {
  const auto& blocks = diagram.blocks;
  const auto member = [&](int b) { return std::binary_search(members.begin(), members.end(), b); };
  const auto local = [&](int b) { return static_cast<int>(std::lower_bound(members.begin(), members.end(), b) - members.begin()); };
  const int m = static_cast<int>(members.size());
  // The feedthrough inputs the members read from each other: (consumer, input) by source.
  std::vector<std::vector<std::pair<int, int>>> consumers(m);
  std::vector<int> waiting(m, 0);
  std::vector<std::vector<char>> cut(m);
  for (int j = 0; j < m; ++j) {
    const FlatBlock& f = blocks[members[j]];
    cut[j].assign(f.sources.size(), 0);
    for (int i = 0; i < f.block->input_count(); ++i) {
      if (!f.block->input_port(i).feedthrough || !member(f.sources[i].first)) continue;
      consumers[local(f.sources[i].first)].emplace_back(j, i);
      ++waiting[j];
    }
  }
  AlgebraicLoop loop;
  std::vector<char> placed(m, 0);
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  while (static_cast<int>(loop.blocks.size()) < m) {
    if (ready.empty()) {  // stalled: cut the first member not placed at its inputs from the others
      const int j = static_cast<int>(std::find(placed.begin(), placed.end(), 0) - placed.begin());
      const FlatBlock& f = blocks[members[j]];
      for (int i = 0; i < f.block->input_count(); ++i) {
        const int src = f.sources[i].first;
        if (!f.block->input_port(i).feedthrough || !member(src) || placed[local(src)]) continue;
        cut[j][i] = 1;
        loop.cuts.emplace_back(members[j], i);
        --waiting[j];
      }
      ready.push(j);
    }
    const int j = ready.top();
    ready.pop();
    if (placed[j]) continue;
    placed[j] = 1;
    loop.blocks.push_back(members[j]);
    for (const auto& [c, i] : consumers[j])
      if (!cut[c][i] && --waiting[c] == 0 && !placed[c]) ready.push(c);
  }
  return loop;
}

LoopCut::LoopCut(const Params& params, AlgebraicLoop loop, std::string description)
    : Block(params), loop_(std::move(loop)), description_(std::move(description)) {
  for (std::size_t j = 0; j < loop_.cuts.size(); ++j) {
    const std::string number = std::to_string(j + 1);  // appended: GCC 12 reports a false overflow in "in" + to_string
    add_input(std::string("in").append(number));
    add_output(std::string("v").append(number));
  }
}

void LoopCut::initialize() {
  std::fill(guesses_.begin(), guesses_.end(), 0.0);  // each run starts from v = 0
  if (solver_) solver_->initialize();
}

namespace {

std::string rate_text(const ProgramBlock& b) {
  if (b.continuous_rate) return "continuous-rate";
  return "every " + std::to_string(b.period_steps) + " steps from step " + std::to_string(b.offset_steps);
}

}  // namespace

void place_loop_cuts(Program& program, std::vector<AlgebraicLoop> loops) {
  if (loops.empty()) return;
  std::vector<ProgramBlock>& blocks = program.blocks_;
  // Each loop's blocks are consecutive in the order (sort.cpp): its LoopCut goes where they start.
  std::sort(loops.begin(), loops.end(), [](const AlgebraicLoop& a, const AlgebraicLoop& b) {
    return *std::min_element(a.blocks.begin(), a.blocks.end()) < *std::min_element(b.blocks.begin(), b.blocks.end());
  });
  std::vector<int> at;  // the old position each LoopCut is placed before, increasing
  for (const AlgebraicLoop& loop : loops) at.push_back(*std::min_element(loop.blocks.begin(), loop.blocks.end()));
  const auto before = [&](int position) {  // how many LoopCuts go before old position `position`
    return static_cast<int>(std::upper_bound(at.begin(), at.end(), position) - at.begin());
  };
  const auto moved = [&](int position) { return position + before(position); };
  for (ProgramBlock& b : blocks)
    for (auto& source : b.sources) source.first = moved(source.first);
  for (ProgramGroup& g : program.groups_) {
    g.begin = moved(g.begin);
    g.end += static_cast<int>(std::lower_bound(at.begin(), at.end(), g.end) - at.begin());
  }
  for (AlgebraicLoop& loop : loops) {
    for (int& b : loop.blocks) b = moved(b);
    for (auto& cut : loop.cuts) cut.first = moved(cut.first);
  }
  std::vector<ProgramBlock> placed;
  placed.reserve(blocks.size() + loops.size());
  std::size_t next_loop = 0;
  for (int old = 0; old < static_cast<int>(blocks.size()); ++old) {
    if (next_loop < at.size() && at[next_loop] == old) {
      placed.emplace_back();
      placed.back().state_offset = blocks[old].state_offset;
      ++next_loop;
    }
    placed.push_back(std::move(blocks[old]));
  }
  blocks = std::move(placed);

  for (std::size_t l = 0; l < loops.size(); ++l) {
    AlgebraicLoop& loop = loops[l];
    const int position = loop.blocks.front() - 1;  // the blocks follow their LoopCut in evaluation order
    const ProgramBlock& first = blocks[position + 1];
    std::vector<std::string> names;
    for (int b : loop.blocks) names.push_back(blocks[b].path);
    names.push_back(blocks[loop.blocks.front()].path);
    std::vector<std::string> cut_names;
    for (const auto& [b, i] : loop.cuts) cut_names.push_back(blocks[b].path + "." + blocks[b].block->input_port(i).name);
    const std::string chain = join(names, " -> ");
    for (int b : loop.blocks) {
      const ProgramBlock& other = blocks[b];
      if (other.continuous_rate != first.continuous_rate || other.period_steps != first.period_steps ||
          other.offset_steps != first.offset_steps)
        throw Error("algebraic loop " + chain + ": its blocks run at different rates ('" + first.path + "' " +
                        rate_text(first) + ", '" + other.path + "' " + rate_text(other) + "), so it cannot be solved",
                    first.where(), "give the loop's blocks one sample_time, or break the loop with a UnitDelay");
    }
    ProgramBlock& pb = blocks[position];
    const std::string description = chain + " solved at " + join(cut_names, ", ");
    auto cut = std::make_unique<LoopCut>(Params(first.path, first.type, first.where()), loop, description);
    std::size_t elements = 0;
    for (const auto& [b, i] : loop.cuts) elements += static_cast<std::size_t>(BlockAccess::input_size(*blocks[b].block, i).count());
    cut->guesses_.assign(elements, 0.0);
    double* guess = cut->guesses_.data();
    for (std::size_t j = 0; j < loop.cuts.size(); ++j) {
      const auto [b, i] = loop.cuts[j];
      ProgramBlock& consumer = blocks[b];
      const auto [src, port] = consumer.sources[i];
      const Size size = BlockAccess::output_size(*blocks[src].block, port);
      // The source's output, read through const: the LoopCut reads it, as the cut input did.
      BlockAccess::bind_input(*cut, static_cast<int>(j), const_cast<double*>(BlockAccess::output_data(*blocks[src].block, port)), size);
      BlockAccess::bind_output(*cut, static_cast<int>(j), guess, size, true);
      BlockAccess::bind_input(*consumer.block, i, guess, size);
      pb.sources.emplace_back(src, port);
      consumer.sources[i] = {position, static_cast<int>(j)};
      guess += size.count();
    }
    for (int b : loop.blocks) blocks[b].solved_in_loop = true;
    BlockAccess::set_period(*cut, first.block->period());
    BlockAccess::set_continuous_rate(*cut, first.continuous_rate);
    cut->loop_ = loop;
    pb.path = "algebraic loop " + chain;
    pb.type = "AlgebraicLoop";
    pb.period_steps = first.period_steps;
    pb.offset_steps = first.offset_steps;
    pb.continuous_rate = first.continuous_rate;
    pb.block = std::move(cut);
    program.notes_.push_back("algebraic loop " + description + " (Newton)");
  }
}

}  // namespace blockrun
