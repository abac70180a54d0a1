#include "engine/arena.hpp"

namespace blockrun {

void allocate(FlatDiagram& diagram, const std::vector<int>& order, Program& program) {
  std::vector<FlatBlock>& blocks = diagram.blocks;
  std::vector<int> position(blocks.size());
  for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  std::vector<std::vector<std::size_t>> offsets(blocks.size());
  std::vector<std::vector<char>> used(blocks.size());
  std::size_t total = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    used[b].assign(blocks[b].output_sizes.size(), 0);
    for (const Size& s : blocks[b].output_sizes) {
      offsets[b].push_back(total);
      total += static_cast<std::size_t>(s.count());
    }
  }
  for (const FlatBlock& f : blocks)
    for (const auto& [src, port] : f.sources) used[src][port] = 1;
  program.arena_.assign(total, 0.0);
  double* arena = program.arena_.data();

  for (int b : order) {
    FlatBlock& f = blocks[b];
    for (int o = 0; o < f.block->output_count(); ++o)
      BlockAccess::bind_output(*f.block, o, arena + offsets[b][o], f.output_sizes[o], used[b][o] != 0);
    for (int i = 0; i < f.block->input_count(); ++i) {
      const auto [src, port] = f.sources[i];
      BlockAccess::bind_input(*f.block, i, arena + offsets[src][port], blocks[src].output_sizes[port]);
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
    ProgramBlock pb;
    pb.continuous_rate = f.continuous_rate;
    pb.state_offset = state_offset;
    pb.state_size = n;
    state_offset += n;
    pb.path = std::move(f.path);
    pb.type = std::move(f.type);
    pb.where = std::move(f.where);
    pb.period_steps = f.sample.period;
    pb.offset_steps = f.sample.offset;
    for (const auto& [src, port] : f.sources) pb.sources.emplace_back(position[src], port);
    pb.block = std::move(f.block);
    program.blocks_.push_back(std::move(pb));
  }
}

}  // namespace blockrun
