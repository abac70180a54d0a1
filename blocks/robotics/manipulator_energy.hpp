#pragma once

#include "blocks/robotics/dynamics_support.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// ManipulatorEnergy (q, qd -> E, T, U): the arm's mechanical energy, for logging (an addition to
// docs/diagram-format.md#45-robotics): T = 1/2 qd^T B(q) qd from the link velocities, U = -sum_i m_i g . p_ci, E = T + U.
// Both inputs are direct feedthrough.
class ManipulatorEnergy final : public DynamicsBlock {
 public:
  static BlockInfo info();
  explicit ManipulatorEnergy(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
};

}  // namespace blockrun::blocks
