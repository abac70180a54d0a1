#include "engine/compile/arena.hpp"

#include <algorithm>

namespace blockrun {

void allocate(FlatDiagram& diagram, const std::vector<int>& order, Program& program) {
  std::vector<FlatBlock>& blocks = diagram.blocks;
  std::vector<int> position(blocks.size());
  for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  program.position_of_flat_ = position;
  // Every output port numbered block by block: block b's outputs are first_output[b] onwards.
  std::vector<std::size_t> first_output(blocks.size() + 1, 0);
  for (std::size_t b = 0; b < blocks.size(); ++b) first_output[b + 1] = first_output[b] + blocks[b].output_sizes.size();
  std::vector<std::size_t> offset(first_output.back());  // each output's place in the arena
  std::vector<char> used(first_output.back(), 0);        // whether any input reads it
  std::size_t total = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (std::size_t o = 0; o < blocks[b].output_sizes.size(); ++o) {
      offset[first_output[b] + o] = total;
      total += static_cast<std::size_t>(blocks[b].output_sizes[o].count());
    }
  for (const FlatBlock& f : blocks)
    for (const auto& [src, port] : f.sources) used[first_output[src] + port] = 1;
  program.arena_.assign(total, 0.0);
  double* arena = program.arena_.data();

  for (int b : order) {
    FlatBlock& f = blocks[b];
    for (int o = 0; o < f.block->output_count(); ++o)
      BlockAccess::bind_output(*f.block, o, arena + offset[first_output[b] + o], f.output_sizes[o],
                               used[first_output[b] + o] != 0);
    for (int i = 0; i < f.block->input_count(); ++i) {
      const auto [src, port] = f.sources[i];
      BlockAccess::bind_input(*f.block, i, arena + offset[first_output[src] + port], blocks[src].output_sizes[port]);
    }
  }
  // Continuous state, once the blocks know their sizes: one slice each, in execution order.
  std::size_t states = 0;
  for (const FlatBlock& f : blocks) states += static_cast<std::size_t>(f.block->continuous_state_size());
  program.continuous_state_.assign(states, 0.0);
  program.state_derivatives_.assign(states, 0.0);
  int state_offset = 0;

  program.blocks_.reserve(order.size());
  for (int b : order) {
    FlatBlock& f = blocks[b];
    const int n = f.block->continuous_state_size();
    BlockAccess::bind_continuous_state(*f.block, program.continuous_state_.data() + state_offset,
                                       program.state_derivatives_.data() + state_offset, n);
    ProgramBlock& pb = program.blocks_.emplace_back();
    pb.continuous_rate = f.continuous_rate;
    pb.state_offset = state_offset;
    pb.state_size = n;
    state_offset += n;
    pb.path = std::move(f.path);
    pb.type = std::move(f.type);
    pb.period_steps = f.sample.period;
    pb.offset_steps = f.sample.offset;
    // The flat block's list, its sources renumbered in execution order (nothing reads it after).
    pb.sources = std::move(f.sources);
    for (auto& [src, port] : pb.sources) src = position[src];
    pb.block = std::move(f.block);
  }
  // The enabled subsystems, consecutive in the order (engine/compile/sort.cpp), listed by where they start.
  const auto state_at = [&](int p) {
    return p < static_cast<int>(program.blocks_.size()) ? program.blocks_[p].state_offset : state_offset;
  };
  std::vector<int> by_start(diagram.groups.size());
  for (std::size_t g = 0; g < by_start.size(); ++g) by_start[g] = static_cast<int>(g);
  std::sort(by_start.begin(), by_start.end(),
            [&](int a, int b) { return position[diagram.groups[a].gate] < position[diagram.groups[b].gate]; });
  std::vector<int> index_of(by_start.size());
  for (std::size_t i = 0; i < by_start.size(); ++i) index_of[by_start[i]] = static_cast<int>(i);
  for (int g : by_start) {
    const FlatGroup& fg = diagram.groups[g];
    ProgramGroup pg;
    pg.begin = position[fg.gate];
    pg.end = pg.begin + (fg.end - fg.gate);
    pg.parent = fg.parent < 0 ? -1 : index_of[fg.parent];
    pg.reset = fg.reset;
    pg.trigger = fg.trigger;
    pg.state_begin = state_at(pg.begin);
    pg.state_end = state_at(pg.end);
    program.groups_.push_back(pg);
  }
}

}  // namespace blockrun
