// What the random sources (RandomNumber, UniformRandomNumber) share: the stream's key from the
// run's seed, the block's seed and its path, the hit counter j, and the discrete step (a new
// draw at each hit, held between hits; hit 0's draw before the first hit). A source says only
// how it turns (key, j, element) into its values: draw().
#pragma once

#include <cstdint>

#include "engine/block.hpp"

namespace blockrun::blocks {

class RandomSource : public Block {
 public:
  void initialize() override;
  void start(RunSetup& setup) override;
  void output(const Step& step) override;
  void update(const Step& step) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;

 protected:
  using Block::Block;
  // Reads and checks `seed`, then adds the output `out` and declares the draw as state. Called by
  // the source's constructor once its own parameters are checked.
  void finish_construction(const Params& params);
  // Writes the draws of hit `hit` to out(0).
  virtual void draw(std::uint64_t key, std::uint64_t hit) = 0;

 private:
  std::uint64_t block_seed_ = 0;
  std::uint64_t key_ = 0;
  std::uint64_t hit_ = 0;  // j: the hits counted from 0
};

}  // namespace blockrun::blocks
