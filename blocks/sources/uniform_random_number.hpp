#pragma once

#include <cstdint>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// UniformRandomNumber (-> out), spec 4.1: draws uniform on [min_e, max_e), y_e = min_e + (max_e -
// min_e) * u(j, e), with u the uniform of blocks/sources/counter_random.hpp for hit j and element e.
// Discrete, held between hits, hit 0's draw before the first hit, as RandomNumber.
class UniformRandomNumber final : public Block {
 public:
  static BlockInfo info();
  explicit UniformRandomNumber(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void start(RunSetup& setup) override;
  void output(const Step& step) override;
  void update(const Step& step) override;

 private:
  void draw();
  Eigen::VectorXd min_, max_;
  std::uint64_t block_seed_ = 0;
  std::uint64_t key_ = 0;
  std::uint64_t hit_ = 0;  // j: the hits counted from 0
};

}  // namespace blockrun::blocks
