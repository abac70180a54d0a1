#include "blocks/sinks/terminator.hpp"

namespace blockrun::blocks {

BlockInfo Terminator::info() {
  return BlockInfo("Terminator", "sinks",
                   "Accepts any signal and does nothing: it documents that an output is deliberately unused (an "
                   "unconnected output is no error). It adds no work to the step loop.")
      .input("in", "any size");
}

Terminator::Terminator(const Params& params) : Block(params) { add_input("in"); }

}  // namespace blockrun::blocks
