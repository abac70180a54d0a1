#include "blocks/sources/step.hpp"

namespace blockrun::blocks {

std::vector<Eigen::VectorXd> elementwise_vectors(const Params& params, std::initializer_list<const char*> names) {
  std::vector<Eigen::VectorXd> values;
  Eigen::Index n = 1;
  const char* widest = nullptr;
  for (const char* name : names) {
    values.push_back(params.vector(name));
    const Eigen::Index len = values.back().size();
    if (len == 0) throw params.error(name, "is empty", "give a number or a non-empty array of numbers");
    if (len == 1) continue;
    if (widest && len != n)
      throw params.error(name,
                         "has " + std::to_string(len) + " elements but '" + widest + "' has " + std::to_string(n) + " elements",
                         "vector parameters are applied element by element: give them the same length, or "
                         "a scalar that applies to every element");
    n = len;
    widest = name;
  }
  for (Eigen::VectorXd& v : values)
    if (v.size() == 1 && n > 1) v = Eigen::VectorXd::Constant(n, v(0));
  return values;
}

BlockInfo StepBlock::info() {
  return BlockInfo("Step", "sources",
                   "A step: y = before while t < time, then y = after (t >= time). Vector parameters give a "
                   "vector output, element by element; a scalar applies to every element.")
      .param(ParamSpec::vector("time", 1, "the step time(s) in seconds"))
      .param(ParamSpec::vector("before", 0, "the value(s) before the step"))
      .param(ParamSpec::vector("after", 1, "the value(s) from the step time on"))
      .output("out", "n x 1, n the length of the longest parameter");
}

StepBlock::StepBlock(const Params& params) : Block(params) {
  auto v = elementwise_vectors(params, {"time", "before", "after"});
  time_ = std::move(v[0]);
  before_ = std::move(v[1]);
  after_ = std::move(v[2]);
  add_output("out");
  declare_piecewise_constant();  // changes only at grid times, even inside an integration
  declare_time_events();         // ... or, under zero crossing, exactly at its time
}

double StepBlock::next_time_event(double t) const {
  double next = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < time_.size(); ++i)
    if (time_(i) > t) next = std::min(next, time_(i));
  return next;
}

void StepBlock::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(time_.size()), 1}); }

void StepBlock::output(const Step& step) {
  auto y = out(0);
  for (Eigen::Index i = 0; i < time_.size(); ++i) y(i, 0) = step.t < time_(i) ? before_(i) : after_(i);
}

}  // namespace blockrun::blocks
