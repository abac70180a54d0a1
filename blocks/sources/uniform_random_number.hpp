#pragma once

#include <cstdint>

#include "blocks/sources/random_source.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// UniformRandomNumber (-> out), docs/diagram-format.md#41-sources: draws uniform on [min_e, max_e), y_e = min_e + (max_e -
// min_e) * u(j, e), with u the uniform of blocks/sources/counter_random.hpp for hit j and element e.
// Discrete, held between hits, hit 0's draw before the first hit, as RandomNumber.
class UniformRandomNumber final : public RandomSource {
 public:
  static BlockInfo info();
  explicit UniformRandomNumber(const Params& params);

  void infer_sizes(SizeContext& sizes) override;

 private:
  void draw(std::uint64_t key, std::uint64_t hit) override;
  Eigen::VectorXd min_, max_;
};

}  // namespace blockrun::blocks
