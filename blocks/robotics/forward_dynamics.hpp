#pragma once

#include <Eigen/Cholesky>

#include "blocks/robotics/dynamics_support.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// ForwardDynamics (q, qd, tau -> qdd), docs/diagram-format.md#45-robotics: the plant of a simulated manipulator,
//   qdd = B(q)^-1 (tau - h(q, qd)),
// solved by a Cholesky factorisation of B (never inverted). A B(q) that is not numerically
// positive definite stops the run with an error naming the block, the step and the time.
// All three inputs are direct feedthrough: integrate qdd with DiscreteIntegrators to close loops.
class ForwardDynamics final : public DynamicsBlock {
 public:
  static BlockInfo info();
  explicit ForwardDynamics(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;

 private:
  // The run failure of a B(q) that is not positive definite, naming q and B.
  [[noreturn]] void refuse(const Step& step, const double* q, const Eigen::MatrixXd& B) const;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace blockrun::blocks
