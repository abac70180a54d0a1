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

UniformRandomNumber::UniformRandomNumber(const Params& params) : RandomSource(params) {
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
  finish_construction(params);
}

void UniformRandomNumber::infer_sizes(SizeContext& sizes) {
  sizes.set_output(0, {static_cast<int>(min_.size()), 1});
}

void UniformRandomNumber::draw(std::uint64_t key, std::uint64_t hit) {
  auto y = out(0);
  for (Eigen::Index e = 0; e < min_.size(); ++e)
    y(e, 0) = counter_random::uniform(key, hit, static_cast<std::uint64_t>(e), min_(e), max_(e));
}

}  // namespace blockrun::blocks
