#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// CubicTrajectory (-> pos, vel, acc), docs/diagram-format.md#41-sources: the cubic with zero velocity at both ends.
//   D = t1 - t0, s = (t - t0)/D, d = final - initial
//   t0 <= t <= t1:  pos = initial + d*(3s^2 - 2s^3)
//                   vel = d*(6s - 6s^2)/D
//                   acc = d*(6 - 12s)/D^2
//   t < t0:         pos = initial, vel = acc = 0
//   t > t1:         pos = final,   vel = acc = 0
// At exactly t0 and t1 the cubic's own values (so acc = +-6d/D^2 there).
class CubicTrajectory final : public Block {
 public:
  static BlockInfo info();
  explicit CubicTrajectory(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

 private:
  Eigen::VectorXd initial_, final_, delta_;
  double t0_, t1_;
};

}  // namespace blockrun::blocks
