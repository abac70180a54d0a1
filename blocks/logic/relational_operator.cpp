#include "blocks/logic/relational_operator.hpp"

#include <functional>

#include "blocks/common/zero_crossings.hpp"

namespace blockrun::blocks {

BlockInfo RelationalOperator::info() {
  return BlockInfo("RelationalOperator", "logic",
                   "Compares its two inputs element by element: y = 1 where u1 op u2 holds, else 0. A 1x1 input "
                   "beside a larger one is expanded. Comparisons are IEEE's: a NaN makes every operator false "
                   "except ~=. Under zero crossing (ode45, cvode) it watches u1 - u2 element by element and keeps "
                   "its output, 0 or 1, between events.")
      .param(ParamSpec::choice("operator", {"==", "~=", "<", "<=", ">", ">="}, "<=",
                               "the comparison u1 op u2 (~= is 'not equal', as in MATLAB)"))
      .input("in1", "u1, the left operand")
      .input("in2", "u2, the right operand")
      .output("out", "1 or 0, element by element");
}

RelationalOperator::RelationalOperator(const Params& params) : Block(params) {
  const std::string& o = params.string("operator");
  op_ = o == "==" ? Op::Equal : o == "~=" ? Op::NotEqual : o == "<" ? Op::Less : o == "<=" ? Op::LessEqual
        : o == ">" ? Op::Greater : Op::GreaterEqual;
  add_input("in1");
  add_input("in2");
  add_output("out");
}

void RelationalOperator::infer_sizes(SizeContext& sizes) {
  const Size y = elementwise_size(sizes, "the operands have one size, or one of them is 1x1");
  for (int i = 0; i < 2; ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  if (locating_events()) {
    holds_.assign(y.count(), 0);
    zero_side_.assign(y.count(), 0);
  }
  sizes.set_output(0, y);
}

template <class Compare>
void RelationalOperator::apply(Compare compare) {
  double* y = out(0).data();
  const double* a = in(0).data();
  const double* b = in(1).data();
  const int sa = stride_[0], sb = stride_[1];
  const Eigen::Index n = output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) y[e] = compare(a[e * sa], b[e * sb]) ? 1.0 : 0.0;
}

void RelationalOperator::output(const Step& step) {
  if (step.keep_modes && locating_events()) {  // inside an integration: the mode (docs/diagram-format.md#events)
    double* y = out(0).data();
    for (std::size_t e = 0; e < holds_.size(); ++e) y[e] = holds_[e] ? 1.0 : 0.0;
    return;
  }
  switch (op_) {
    case Op::Equal: return apply(std::equal_to<double>());
    case Op::NotEqual: return apply(std::not_equal_to<double>());
    case Op::Less: return apply(std::less<double>());
    case Op::LessEqual: return apply(std::less_equal<double>());
    case Op::Greater: return apply(std::greater<double>());
    case Op::GreaterEqual: return apply(std::greater_equal<double>());
  }
}

void RelationalOperator::zero_crossings(const Step&, double* g) const {
  const double* a = in(0).data();
  const double* b = in(1).data();
  const int sa = stride_[0], sb = stride_[1];
  for (std::size_t e = 0; e < holds_.size(); ++e) g[e] = past_zero(a[e * sa] - b[e * sb], zero_side_[e]);
}

// "u1 - u2"; "u1(2) - u2(2)" for vectors, "u1(2) - u2" beside a 1x1 u2.
std::string RelationalOperator::zero_crossing_name(int e) const {
  return element_name("u1", e, input_size(0).count()) + " - " + element_name("u2", e, input_size(1).count());
}

// At a located event (at_event) operands met exactly are crossing: an order (<, <=, >, >=) takes
// the output past the crossing; == and ~= the output they have on both sides of it.
template <class Compare>
bool RelationalOperator::set_modes(Compare compare, bool at_event) {
  const double* a = in(0).data();
  const double* b = in(1).data();
  const int sa = stride_[0], sb = stride_[1];
  const bool order = op_ != Op::Equal && op_ != Op::NotEqual;
  bool changed = false;
  for (std::size_t e = 0; e < holds_.size(); ++e) {
    const bool on_it = at_event && a[e * sa] == b[e * sb];
    const char now = !on_it ? (compare(a[e * sa], b[e * sb]) ? 1 : 0) : order ? !holds_[e] : op_ == Op::NotEqual;
    // The side of u1 - u2 past the crossing: where the new output holds.
    const bool holds_above = op_ == Op::Greater || op_ == Op::GreaterEqual;
    zero_side_[e] = on_it && order ? ((now != 0) == holds_above ? 1 : -1) : 0;
    changed = changed || now != holds_[e];
    holds_[e] = now;
  }
  return changed;
}

bool RelationalOperator::refresh_modes(const Step& step) {
  const bool at = step.at_event;
  switch (op_) {
    case Op::Equal: return set_modes(std::equal_to<double>(), at);
    case Op::NotEqual: return set_modes(std::not_equal_to<double>(), at);
    case Op::Less: return set_modes(std::less<double>(), at);
    case Op::LessEqual: return set_modes(std::less_equal<double>(), at);
    case Op::Greater: return set_modes(std::greater<double>(), at);
    case Op::GreaterEqual: return set_modes(std::greater_equal<double>(), at);
  }
  return false;
}

}  // namespace blockrun::blocks
