#pragma once

#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Relay (in -> out), docs/diagram-format.md#48-simulinks-common-blocks, discrete with state, direct feedthrough, element by element: the
// state s switches on when u >= on_point, off when u <= off_point (on is tested first), and is
// kept in between; y_k = on_value or off_value for the state after step k's switching.
class Relay final : public Block {
 public:
  static BlockInfo info();
  explicit Relay(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 private:
  // The state after switching on input x from state `on`.
  bool next(bool on, double x) const { return x >= on_point_ ? true : x <= off_point_ ? false : on; }
  double on_point_;
  double off_point_;
  double on_value_;
  double off_value_;
  bool initial_on_;
  std::vector<char> on_;
};

}  // namespace blockrun::blocks
