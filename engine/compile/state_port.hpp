// State outputs (Block::add_state_output, docs/diagram-format.md#events): an output that shows
// only its block's state. In the flat diagram each one is a StatePort placed just before its
// block, and every link from the block's state output reads the StatePort instead. A StatePort
// has no direct-feedthrough input, so the sort puts it first and a loop from the state back into
// its own block (an Integrator's `state` -> Gain -> `x0`) is no algebraic loop; and it runs before
// its block at every time, so it shows the state before any reset at the same instant. Not in the
// registry: the engine makes them.
#pragma once

#include "engine/block.hpp"

namespace blockrun {

class StatePort final : public Block {
 public:
  // Its input is the owner's state output itself, read for its size only (not feedthrough).
  StatePort(const Params& params, Block& owner, int port) : Block(params), owner_(owner), port_(port) {
    add_input(owner.output_port(port).name, /*feedthrough=*/false);
    add_output(owner.output_port(port).name);
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  void output(const Step&) override { owner_.state_output(port_, out(0)); }

 private:
  Block& owner_;
  int port_;
};

}  // namespace blockrun
