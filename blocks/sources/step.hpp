#pragma once

#include <initializer_list>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Step (-> out), docs/diagram-format.md#41-sources (the class is StepBlock so as not to hide blockrun::Step), element by element:
//   y_i = before_i  while t < time_i,
//   y_i = after_i   once t >= time_i.
// A scalar parameter is expanded to the largest parameter's size; vectors of different sizes
// are refused.
class StepBlock final : public Block {
 public:
  static BlockInfo info();
  explicit StepBlock(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void output(const Step& step) override;
  // docs/diagram-format.md#events: the earliest step time after t.
  double next_time_event(double t) const override;
  const char* time_event_name() const override { return "step"; }

 private:
  Eigen::VectorXd time_, before_, after_;
};

// Shared by Step, Sine and Ramp: reads the vector parameters `names` and expands the scalars
// among them to the largest one's length. Vectors of two different lengths (both > 1) are
// refused at the second one, naming the first.
std::vector<Eigen::VectorXd> elementwise_vectors(const Params& params, std::initializer_list<const char*> names);

}  // namespace blockrun::blocks
