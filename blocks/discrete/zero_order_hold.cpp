#include "blocks/discrete/zero_order_hold.hpp"

namespace blockrun::blocks {

BlockInfo ZeroOrderHold::info() {
  return BlockInfo("ZeroOrderHold", "discrete",
                   "Samples its input and holds it: y = u at each hit of the block, held between hits (zeros "
                   "before the first hit). A discrete block: its period is dt unless it has a sample_time, also "
                   "under a continuous solver, so it turns a continuous signal into a sampled one. Direct "
                   "feedthrough.")
      .input("in", "u, any size (direct feedthrough)")
      .output("out", "y, the size of u");
}

ZeroOrderHold::ZeroOrderHold(const Params& params) : Block(params) {
  add_input("in", /*feedthrough=*/true);
  add_output("out");
  declare_state();  // the held sample: the engine treats the block as discrete
}

void ZeroOrderHold::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void ZeroOrderHold::output(const Step&) { out(0) = in(0); }

}  // namespace blockrun::blocks
