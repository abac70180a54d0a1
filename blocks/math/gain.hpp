#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Gain (in -> out), docs/diagram-format.md#42-math:
//   elementwise:  y = K .* u   (a scalar K or u is expanded to the other's size)
//   matrix:       y = K * u
//   matrix_right: y = u * K
class Gain final : public Block {
 public:
  static BlockInfo info();
  explicit Gain(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step&) override;
  StepFunction output_function() const override { return scale_; }

 private:
  template <int N>
  static void scale(Block& gain, const Step&);  // y = K u, K a scalar, N elements (0: count_)
  void output_matrix_gain();  // a gain with more than one element
  enum class Multiplication { Elementwise, Matrix, MatrixRight };
  Eigen::MatrixXd gain_;
  Multiplication multiplication_;
  bool scalar_gain_;
  double scalar_ = 0;         // K, when it is a scalar
  Eigen::Index count_ = 0;    // elements of u (and y, with a scalar K)
  StepFunction scale_ = nullptr;  // a scalar K's y = K u for u's count (null: a matrix K)
};

}  // namespace blockrun::blocks
