#include "blocks/sources/clock.hpp"

namespace blockrun::blocks {

BlockInfo Clock::info() {
  return BlockInfo("Clock", "sources",
                   "Outputs the simulation time: y_k = t_k = t_start + k*dt, computed from the step number k.")
      .output("out", "t_k, 1x1");
}

Clock::Clock(const Params& params) : Block(params) {
  add_output("out");
  declare_output_repeatable();
}

void Clock::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {1, 1}); }

void Clock::output(const Step& step) { out(0)(0, 0) = step.t; }

}  // namespace blockrun::blocks
