#include "blocks/math/min_max.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo MinMax::info() {
  return BlockInfo("MinMax", "math",
                   "The minimum or maximum of its inputs. With one input, over that input's elements into a 1x1 "
                   "output; with several, element by element (a 1x1 input beside larger ones is expanded). A NaN "
                   "among the operands gives NaN. Under zero crossing (ode45, cvode) it keeps which operand is the "
                   "extreme, element by element, and watches the extreme minus each operand.")
      .param(ParamSpec::choice("function", {"min", "max"}, "min", "the minimum or the maximum"))
      .param(ParamSpec::integer("inputs", 1, "the number of inputs, >= 1"))
      .input("in1..inN", "the operands")
      .output("out", "1x1 with one input, else the inputs' size");
}

MinMax::MinMax(const Params& params) : Block(params), max_(params.string("function") == "max") {
  const long n = params.integer("inputs");
  if (n < 1) throw params.error("inputs", "is " + std::to_string(n) + ": a MinMax needs at least one input");
  if (n > 1024) throw params.error("inputs", "is " + std::to_string(n) + ": at most 1024 inputs");
  for (long i = 0; i < n; ++i) add_input("in" + std::to_string(i + 1));
  count_inputs_by({"inputs", ""});
  stride_.assign(n, 1);
  add_output("out");
}

void MinMax::infer_sizes(SizeContext& sizes) {
  const bool over_elements = input_count() == 1;
  const Size y = over_elements ? Size{1, 1} : elementwise_size(sizes, "the operands have one size, or are 1x1");
  if (!over_elements)
    for (int i = 0; i < input_count(); ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  const int operands = over_elements ? sizes.input(0).count() : input_count();
  operands_ = locating_events() && operands >= 2 ? operands : 0;
  extreme_.assign(operands_ > 0 ? y.count() : 0, 0);
  zero_side_.assign(extreme_.size() * operands_, 0);
  sizes.set_output(0, y);
}

namespace {
// The better of a running value and a new operand; NaN wins.
inline double pick(double best, double x, bool max) {
  if (std::isnan(x)) return x;
  return max ? (x > best ? x : best) : (x < best ? x : best);
}
}  // namespace

void MinMax::output(const Step& step) {
  double* y = out(0).data();
  if (step.keep_modes && !extreme_.empty()) {  // inside an integration: the kept extreme (docs/diagram-format.md#events)
    for (std::size_t e = 0; e < extreme_.size(); ++e) y[e] = operand(extreme_[e], static_cast<Eigen::Index>(e));
    return;
  }
  const int inputs = input_count();
  if (inputs == 1) {
    const auto u = in(0);
    double best = u.data()[0];
    for (Eigen::Index i = 1; i < u.size() && !std::isnan(best); ++i) best = pick(best, u.data()[i], max_);
    y[0] = best;
    return;
  }
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) {
    double best = in(0).data()[e * stride_[0]];
    for (int i = 1; i < inputs && !std::isnan(best); ++i) best = pick(best, in(i).data()[e * stride_[i]], max_);
    y[e] = best;
  }
}

// Output element e's functions: g[e*operands + i] = y_e - u_i, y_e the kept extreme.
void MinMax::zero_crossings(const Step&, double* g) const {
  for (std::size_t e = 0; e < extreme_.size(); ++e) {
    const auto element = static_cast<Eigen::Index>(e);
    const double y = operand(extreme_[e], element);
    for (int i = 0; i < operands_; ++i) g[e * operands_ + i] = past_zero(y - operand(i, element), zero_side_[e * operands_ + i]);
  }
}

// "max - u(2)" over one input's elements; "max - u2" for inputs, "max(3) - u2(3)" for vectors
// ("max(3) - u2" beside a 1x1 u2).
std::string MinMax::zero_crossing_name(int f) const {
  const int e = f / operands_, i = f % operands_;
  const long n = static_cast<long>(extreme_.size());
  const std::string y = element_name(max_ ? "max" : "min", e, n);
  if (input_count() == 1) return y + " - " + element_name("u", i, operands_);
  return y + " - " + element_name("u" + std::to_string(i + 1), e, input_size(i).count());
}

// The extreme by output()'s rule: the first operand wins among equals, a NaN wins; but at a
// located event an operand met exactly by another is being passed: the other takes over.
bool MinMax::refresh_modes(const Step& step) {
  bool changed = false;
  std::fill(zero_side_.begin(), zero_side_.end(), 0);
  for (std::size_t e = 0; e < extreme_.size(); ++e) {
    const auto element = static_cast<Eigen::Index>(e);
    int best = 0;
    for (int i = 1; i < operands_ && !std::isnan(operand(best, element)); ++i) {
      const double x = operand(i, element), y = operand(best, element);
      if (std::isnan(x) || (max_ ? x > y : x < y)) best = i;
    }
    const int kept = extreme_[e];
    if (step.at_event && operand(best, element) == operand(kept, element)) {
      for (int i = 0; i < operands_; ++i)
        if (i != kept && operand(i, element) == operand(kept, element)) {
          best = i;
          zero_side_[e * operands_ + kept] = max_ ? 1 : -1;  // y - u_kept, just past 0
          break;
        }
    }
    changed = changed || best != extreme_[e];
    extreme_[e] = best;
  }
  return changed;
}

}  // namespace blockrun::blocks
