#pragma once

#include <Eigen/Geometry>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// PoseError (Td, T -> e), docs/diagram-format.md#52-orientation: the pose error of Siciliano 3.7.3,
//   e = [p_d - p; e_O],  e_O = eta eps_d - eta_d eps - eps_d x eps,
// (eta, eps) and (eta_d, eps_d) the unit quaternions of T and Td, each taken with eta >= 0.
// Td and T are each a 4x4 homogeneous matrix or a 7x1 [x, y, z, qw, qx, qy, qz] (normalised here).
class PoseError final : public Block {
 public:
  static BlockInfo info();
  explicit PoseError(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;

 private:
  // Position and unit quaternion (w >= 0) of input i; false if its quaternion is zero.
  bool read_pose(int i, Eigen::Vector3d& p, Eigen::Quaterniond& q) const;
  bool matrix_[2] = {false, false};  // input i is 4x4 (else 7x1)
};

}  // namespace blockrun::blocks
