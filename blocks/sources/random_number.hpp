#pragma once

#include <cstdint>

#include "blocks/sources/random_source.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// RandomNumber (-> out), docs/diagram-format.md#41-sources: normally distributed draws, y_e = mean_e + std_e * z(j, e), with
// z the standard normal of blocks/sources/counter_random.hpp for hit j and element e. Discrete: a
// new draw at each hit, held between hits; before the first hit the output is hit 0's draw (the
// block's initial state). Vector parameters give a vector of independent draws.
class RandomNumber final : public RandomSource {
 public:
  static BlockInfo info();
  explicit RandomNumber(const Params& params);

  void infer_sizes(SizeContext& sizes) override;

 private:
  void draw(std::uint64_t key, std::uint64_t hit) override;
  Eigen::VectorXd mean_, std_;
};

}  // namespace blockrun::blocks
