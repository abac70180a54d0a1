#pragma once

#include "blocks/robotics/dynamics_support.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// ManipulatorDynamics (q, qd -> B, h), docs/diagram-format.md#45-robotics: the terms of the joint-space model
//   tau = B(q) qdd + C(q, qd) qd + G(q) = B(q) qdd + h(q, qd)
// B (n x n) by the composite-rigid-body algorithm, h (n x 1) by recursive Newton-Euler with
// qdd = 0. Both inputs are direct feedthrough.
class ManipulatorDynamics final : public DynamicsBlock {
 public:
  static BlockInfo info();
  explicit ManipulatorDynamics(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
};

}  // namespace blockrun::blocks
