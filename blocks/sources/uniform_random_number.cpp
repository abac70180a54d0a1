#include "blocks/sources/uniform_random_number.hpp"

#include <cmath>

#include "blocks/sources/counter_random.hpp"
#include "blocks/sources/step.hpp"

namespace blockrun::blocks {

BlockInfo UniformRandomNumber::info() {
  return BlockInfo("UniformRandomNumber", "sources",
                   "Uniformly distributed random numbers on [min, max). " +
                       std::string(counter_random::kStreamText))
      .param(ParamSpec::vector("min", 0, "the lower bound(s), included"))
      .param(ParamSpec::vector("max", 1, "the upper bound(s), excluded; each > its min"))
      .param(counter_random::seed_param())
      .output("out", "n x 1, n the length of the longest parameter");
}

UniformRandomNumber::UniformRandomNumber(const Params& params) : Block(params) {
  auto v = elementwise_vectors(params, {"min", "max"});
  min_ = std::move(v[0]);
  max_ = std::move(v[1]);
  for (Eigen::Index i = 0; i < min_.size(); ++i)
    if (!(min_(i) < max_(i)))
      throw params.error("max",
                         "must be > min, found min = " + number_text(min_(i)) + " and max = " + number_text(max_(i)) +
                             (min_.size() > 1 ? " (element " + std::to_string(i + 1) + ")" : ""),
                         "the draws are uniform on [min, max): give min < max");
    else if (!std::isfinite(max_(i) - min_(i)))
      throw params.error("max", "minus min overflows: max - min = " + number_text(max_(i) - min_(i)) +
                                    (min_.size() > 1 ? " (element " + std::to_string(i + 1) + ")" : ""),
                         "give bounds whose difference is a finite number");
  block_seed_ = counter_random::block_seed(params);
  key_ = counter_random::key(0, block_seed_, path());
  add_output("out");
  declare_state();  // discrete: its draw is its state, renewed at each hit
}

void UniformRandomNumber::infer_sizes(SizeContext& sizes) {
  sizes.set_output(0, {static_cast<int>(min_.size()), 1});
}

void UniformRandomNumber::draw() {
  auto y = out(0);
  for (Eigen::Index e = 0; e < min_.size(); ++e)
    y(e, 0) = counter_random::uniform(key_, hit_, static_cast<std::uint64_t>(e), min_(e), max_(e));
}

void UniformRandomNumber::initialize() {
  hit_ = 0;
  draw();
}

void UniformRandomNumber::start(RunSetup& setup) {
  key_ = counter_random::key(setup.seed, block_seed_, path());
  draw();
}

void UniformRandomNumber::output(const Step&) { draw(); }

void UniformRandomNumber::update(const Step&) { ++hit_; }

}  // namespace blockrun::blocks
