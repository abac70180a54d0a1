// Enabled subsystems (docs/diagram-format.md#48-simulinks-common-blocks): a Subsystem with `enable: true` becomes, in the flat diagram, a
// group of consecutive blocks in the execution order, opened by an EnableGate (the subsystem's
// `enable` port) and closed by one HeldOutport per Outport. The step loop tests the gate once per
// step and skips the whole group while it is closed (engine/run/simulator.cpp), so the blocks inside
// run none of their phases, their states are frozen, and the HeldOutports keep the outputs of the
// last enabled step (zeros before the first). Neither is in the registry: the engine makes them.
#pragma once

#include "engine/block.hpp"

namespace blockrun {

// The subsystem's `enable` input (direct feedthrough, any size): open while any element is > 0
// (Simulink's rule for a vector enable; NaN is not > 0). No outputs: the simulator reads it.
class EnableGate final : public Block {
 public:
  explicit EnableGate(const Params& params) : Block(params) { add_input("enable"); }
  void infer_sizes(SizeContext&) override {}
  bool open() const {
    const ConstSignal e = in(0);
    const double* v = e.data();
    for (Eigen::Index i = 0, n = e.size(); i < n; ++i)
      if (v[i] > 0) return true;
    return false;
  }
};

// One output of an enabled subsystem: a copy of what feeds its Outport inside, made only while
// the subsystem runs, so that outside it holds.
class HeldOutport final : public Block {
 public:
  explicit HeldOutport(const Params& params) : Block(params) {
    add_input("in");
    add_output("out");
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  void output(const Step&) override { out(0) = in(0); }
};

}  // namespace blockrun
