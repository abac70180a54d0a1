#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// PoseFromVector (in -> T), docs/diagram-format.md#52-orientation: [x, y, z, qw, qx, qy, qz] (orientation = quaternion,
// normalised) or [x, y, z, roll, pitch, yaw] (orientation = rpy, R = Rz(yaw) Ry(pitch) Rx(roll)) to
// the 4x4 homogeneous matrix.
class PoseFromVector final : public Block {
 public:
  static BlockInfo info();
  explicit PoseFromVector(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;

 private:
  bool rpy_;
};

}  // namespace blockrun::blocks
