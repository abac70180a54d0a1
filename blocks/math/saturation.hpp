#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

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
// Under zero crossing (docs/diagram-format.md#events) it watches u_i - U_i and u_i - L_i (each
// finite limit) and keeps each element's mode, below / inside / above: inside an integration an
// element gives L_i, u_i or U_i by its mode, even where u_i has crossed a limit since.
class Saturation final : public Block {
 public:
  static BlockInfo info();
  explicit Saturation(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  int zero_crossing_count() const override { return static_cast<int>(watched_.size()); }
  void zero_crossings(const Step&, double* g) const override;
  std::string zero_crossing_name(int i) const override;
  bool refresh_modes(const Step&) override;

 private:
  enum Mode : signed char { Below = -1, Inside = 0, Above = 1 };
  Mode mode_of(double u, Eigen::Index i) const { return u < lower_(i) ? Below : u > upper_(i) ? Above : Inside; }
  double input(Eigen::Index i) const { return in(0).data()[expand_input_ ? 0 : i]; }
  void output_in_modes();

  Eigen::VectorXd lower_given_, upper_given_;  // as written (a missing limit: -inf / +inf)
  Eigen::VectorXd lower_, upper_;              // one per output element, set at size time
  bool expand_input_ = false;
  // Under zero crossing: the limit each function watches (an infinite limit is watched by none),
  // and each element's mode as the last major time left it.
  struct Watched {
    int element;
    bool upper;
  };
  std::vector<Watched> watched_;
  std::vector<Mode> mode_;
  std::vector<signed char> zero_side_;  // per function: past_zero's side (blocks/common/zero_crossings.hpp)
};

}  // namespace blockrun::blocks
