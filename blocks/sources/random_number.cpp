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

RandomNumber::RandomNumber(const Params& params) : RandomSource(params) {
  auto v = elementwise_vectors(params, {"mean", "std"});
  mean_ = std::move(v[0]);
  std_ = std::move(v[1]);
  for (Eigen::Index i = 0; i < std_.size(); ++i)
    if (!(std_(i) >= 0))
      throw params.error("std", "must be >= 0, found " + number_text(std_(i)) +
                                    (std_.size() > 1 ? " (element " + std::to_string(i + 1) + ")" : ""),
                         "a standard deviation is not negative: did you mean " + number_text(-std_(i)) + "?");
  finish_construction(params);
}

void RandomNumber::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(mean_.size()), 1}); }

void RandomNumber::draw(std::uint64_t key, std::uint64_t hit) {
  auto y = out(0);
  for (Eigen::Index e = 0; e < mean_.size(); ++e)
    y(e, 0) = mean_(e) + std_(e) * counter_random::normal(key, hit, static_cast<std::uint64_t>(e));
}

}  // namespace blockrun::blocks
