#pragma once

#include <cstdint>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// RandomNumber (-> out), spec 4.1: normally distributed draws, y_e = mean_e + std_e * z(j, e), with
// z the standard normal of blocks/sources/counter_random.hpp for hit j and element e. Discrete: a
// new draw at each hit, held between hits; before the first hit the output is hit 0's draw (the
// block's initial state). Vector parameters give a vector of independent draws.
class RandomNumber final : public Block {
 public:
  static BlockInfo info();
  explicit RandomNumber(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void start(RunSetup& setup) override;
  void output(const Step& step) override;
  void update(const Step& step) override;

 private:
  void draw();
  Eigen::VectorXd mean_, std_;
  std::uint64_t block_seed_ = 0;
  std::uint64_t key_ = 0;
  std::uint64_t hit_ = 0;  // j: the hits counted from 0
};

}  // namespace blockrun::blocks
