#include "blocks/sources/random_number.hpp"

#include "blocks/sources/counter_random.hpp"
#include "blocks/sources/step.hpp"

namespace blockrun::blocks {

BlockInfo RandomNumber::info() {
  return BlockInfo("RandomNumber", "sources",
                   "Normally distributed random numbers: y = mean + std*z, z standard normal. " +
                       std::string(counter_random::kStreamText))
      .param(ParamSpec::vector("mean", 0, "the mean(s)"))
      .param(ParamSpec::vector("std", 1, "the standard deviation(s), >= 0"))
      .param(counter_random::seed_param())
      .output("out", "n x 1, n the length of the longest parameter");
}

RandomNumber::RandomNumber(const Params& params) : Block(params) {
  auto v = elementwise_vectors(params, {"mean", "std"});
  mean_ = std::move(v[0]);
  std_ = std::move(v[1]);
  for (Eigen::Index i = 0; i < std_.size(); ++i)
    if (!(std_(i) >= 0))
      throw params.error("std", "must be >= 0, found " + number_text(std_(i)) +
                                    (std_.size() > 1 ? " (element " + std::to_string(i + 1) + ")" : ""),
                         "a standard deviation is not negative: did you mean " + number_text(-std_(i)) + "?");
  block_seed_ = counter_random::block_seed(params);
  key_ = counter_random::key(0, block_seed_, path());
  add_output("out");
  declare_state();  // discrete: its draw is its state, renewed at each hit
}

void RandomNumber::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(mean_.size()), 1}); }

void RandomNumber::draw() {
  auto y = out(0);
  for (Eigen::Index e = 0; e < mean_.size(); ++e)
    y(e, 0) = mean_(e) + std_(e) * counter_random::normal(key_, hit_, static_cast<std::uint64_t>(e));
}

void RandomNumber::initialize() {
  hit_ = 0;
  draw();
}

void RandomNumber::start(RunSetup& setup) {
  key_ = counter_random::key(setup.seed, block_seed_, path());
  draw();
}

void RandomNumber::output(const Step&) { draw(); }

void RandomNumber::update(const Step&) { ++hit_; }

}  // namespace blockrun::blocks
