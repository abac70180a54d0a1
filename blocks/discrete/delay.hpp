#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Delay (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y_k = u_{k-N} counted in hits, `initial` for the first N hits; not
// direct feedthrough. A ring of N records (columns of one matrix) allocated before the run; with
// N = 1 it is UnitDelay. `initial` is sized as UnitDelay's (a non-scalar one sets the output's
// size before the input's, so the block can close a loop).
class Delay final : public Block {
 public:
  static BlockInfo info();
  explicit Delay(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  long length_;
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd ring_;  // count x N: column `head_` holds u_{k-N}
  Eigen::Index head_ = 0;
};

}  // namespace blockrun::blocks
