#pragma once

#include "blocks/robotics/dynamics_support.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// InverseDynamics (q, qd, qdd -> tau), docs/diagram-format.md#45-robotics: the joint torques that produce qdd,
//   tau = B(q) qdd + C(q, qd) qd + G(q) = B(q) qdd + h(q, qd),
// by the recursive Newton-Euler algorithm (O(n), B is never formed). All inputs are direct
// feedthrough.
class InverseDynamics final : public DynamicsBlock {
 public:
  static BlockInfo info();
  explicit InverseDynamics(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
};

}  // namespace blockrun::blocks
