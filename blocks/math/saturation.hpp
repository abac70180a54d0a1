#pragma once

#include <Eigen/Core>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Saturation (in -> out), docs/diagram-format.md#42-math: `lower` L and `upper` U, each a scalar or a vector, "inf" /
// "-inf" allowed, each may be left out (no limit on that side).
//   y_i = L_i if u_i < L_i;  U_i if u_i > U_i;  u_i otherwise   (a nan input stays nan)
// A scalar limit applies to every element (the input may then be any size). A vector limit of
// length n needs an n x 1 input, or a 1x1 input, which is expanded to n x 1 (Simulink's scalar
// expansion); two vector limits must have one length. Refused: L_i > U_i (L_i = U_i is allowed
// and outputs L_i), lower = +inf or upper = -inf. Direct feedthrough.
class Saturation final : public Block {
 public:
  static BlockInfo info();
  explicit Saturation(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;

 private:
  Eigen::VectorXd lower_given_, upper_given_;  // as written (a missing limit: -inf / +inf)
  Eigen::VectorXd lower_, upper_;              // one per output element, set at size time
  bool expand_input_ = false;
};

}  // namespace blockrun::blocks
