#include "blocks/sources/random_source.hpp"

#include <algorithm>

#include "blocks/sources/counter_random.hpp"

namespace blockrun::blocks {

void RandomSource::finish_construction(const Params& params) {
  block_seed_ = counter_random::block_seed(params);
  key_ = counter_random::key(0, block_seed_, path());
  add_output("out");
  declare_state();  // discrete: its draw is its state, renewed at each hit
}

void RandomSource::initialize() {
  hit_ = 0;
  draw(key_, hit_);
}

void RandomSource::start(RunSetup& setup) {
  key_ = counter_random::key(setup.seed, block_seed_, path());
  draw(key_, hit_);
}

void RandomSource::output(const Step&) { draw(key_, hit_); }

void RandomSource::update(const Step&) { ++hit_; }

// docs/diagram-format.md#operating-points: j, the hits counted so far (the draws are a function
// of the key and j).
int RandomSource::discrete_state_size() const { return 1; }
void RandomSource::save_state(double* to) const { to[0] = static_cast<double>(hit_); }
void RandomSource::restore_state(const double* from) { hit_ = static_cast<std::uint64_t>(from[0]); }

}  // namespace blockrun::blocks
