#pragma once

#include "blocks/common/linear_system.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// StateSpace (u -> y), continuous (docs/diagram-format.md#47-continuous): x' = A x + B u, y = C x + D u, x(t_start) =
// initial. u is m x 1, y p x 1. Direct feedthrough only when D has a non-zero element.
class StateSpace final : public Block {
 public:
  static BlockInfo info();
  explicit StateSpace(const Params& params);
  // A block of another type that integrates a linear system (TransferFunction).
  StateSpace(const Params& params, LinearSystem system);

  void infer_sizes(SizeContext& sizes) override;
  int continuous_state_size() const override { return system_.states(); }
  void initialize() override;
  void output(const Step& step) override;
  void derivatives(const Step& step) override;

 private:
  LinearSystem system_;
};

// TransferFunction (u -> y), continuous (docs/diagram-format.md#47-continuous): num(s)/den(s), proper, SISO, zero initial
// state, integrated as its controllable canonical state space. Direct feedthrough only when the
// numerator's degree equals the denominator's.
struct TransferFunction {
  static BlockInfo info();
};

}  // namespace blockrun::blocks
