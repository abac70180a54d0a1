#pragma once

#include "blocks/common/linear_system.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// DiscreteTransferFunction (u -> y), SISO, docs/diagram-format.md#43-discrete: with b_0..b_n the numerator padded on the
// left with zeros and a_0..a_n the denominator (descending powers of z),
//   a_0 y_k + a_1 y_{k-1} + ... + a_n y_{k-n} = b_0 u_k + b_1 u_{k-1} + ... + b_n u_{k-n},
// counting in hits, u and y zero before the first hit: the difference equation itself, with the
// last n inputs and outputs as state. Direct feedthrough only when b_0 != 0.
class DiscreteTransferFunction final : public Block {
 public:
  static BlockInfo info();
  explicit DiscreteTransferFunction(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  TransferFunctionCoefficients tf_;
  Eigen::VectorXd past_u_, past_y_;  // element i-1 holds u_{k-i}, y_{k-i}
  double y_ = 0;                     // y_k, as output computed it
};

}  // namespace blockrun::blocks
