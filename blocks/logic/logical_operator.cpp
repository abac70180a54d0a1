#include "blocks/logic/logical_operator.hpp"

#include <string>

namespace blockrun::blocks {

BlockInfo LogicalOperator::info() {
  return BlockInfo("LogicalOperator", "logic",
                   "A logical operation on its inputs, element by element (a 1x1 input beside larger ones is "
                   "expanded): AND, OR, NAND, NOR, XOR (true when an odd number of inputs are), or NOT (one "
                   "input). An input is true when it is non-zero (a NaN is true); the output is 1 or 0. With one "
                   "input, every operator but NOT works over the input's elements into a 1x1 output.")
      .param(ParamSpec::choice("operator", {"AND", "OR", "NAND", "NOR", "XOR", "NOT"}, "AND", "the operation"))
      .param(ParamSpec::integer("inputs", 2, "the number of inputs, >= 1 (NOT: 1, its default)"))
      .input("in1..inN", "the operands (non-zero: true)")
      .output("out", "1 or 0");
}

LogicalOperator::LogicalOperator(const Params& params) : Block(params) {
  const std::string& o = params.string("operator");
  op_ = o == "OR" ? Op::Or : o == "NAND" ? Op::Nand : o == "NOR" ? Op::Nor : o == "XOR" ? Op::Xor
        : o == "NOT" ? Op::Not : Op::And;
  long n = params.integer("inputs");
  if (op_ == Op::Not) {
    if (params.given("inputs") && n != 1)
      throw params.error("inputs", "is " + std::to_string(n) + " but NOT takes exactly one input",
                         "leave 'inputs' out for NOT, or choose NAND/NOR to negate several inputs");
    n = 1;
  }
  if (n < 1) throw params.error("inputs", "is " + std::to_string(n) + ": a LogicalOperator needs at least one input");
  if (n > 1024) throw params.error("inputs", "is " + std::to_string(n) + ": at most 1024 inputs");
  reduce_ = n == 1 && op_ != Op::Not;
  for (long i = 0; i < n; ++i) add_input("in" + std::to_string(i + 1));
  if (op_ == Op::Not)
    count_inputs_by({"operator", "choose an operator other than NOT (which takes one input) and set `inputs`"});
  else
    count_inputs_by({"inputs", ""});
  stride_.assign(n, 1);
  add_output("out");
}

void LogicalOperator::infer_sizes(SizeContext& sizes) {
  if (reduce_) {
    sizes.input(0);
    return sizes.set_output(0, {1, 1});
  }
  const Size y = elementwise_size(sizes, "the operands have one size, or are 1x1");
  for (int i = 0; i < input_count(); ++i) stride_[i] = sizes.input(i) == y ? 1 : 0;
  sizes.set_output(0, y);
}

void LogicalOperator::output(const Step&) {
  double* y = out(0).data();
  if (op_ == Op::Not) {
    const double* u = in(0).data();
    const Eigen::Index n = output_size(0).count();
    for (Eigen::Index e = 0; e < n; ++e) y[e] = u[e] != 0 ? 0.0 : 1.0;
    return;
  }
  // Counts the true operands of element e (over one input's elements when reducing).
  const int inputs = input_count();
  const Eigen::Index n = reduce_ ? 1 : output_size(0).count();
  for (Eigen::Index e = 0; e < n; ++e) {
    long count = 0, total = 0;
    if (reduce_) {
      const auto u = in(0);
      total = u.size();
      for (Eigen::Index i = 0; i < u.size(); ++i) count += u.data()[i] != 0;
    } else {
      total = inputs;
      for (int i = 0; i < inputs; ++i) count += in(i).data()[e * stride_[i]] != 0;
    }
    bool v = false;
    switch (op_) {
      case Op::And: v = count == total; break;
      case Op::Or: v = count > 0; break;
      case Op::Nand: v = count != total; break;
      case Op::Nor: v = count == 0; break;
      case Op::Xor: v = count % 2 == 1; break;
      case Op::Not: break;
    }
    y[e] = v ? 1.0 : 0.0;
  }
}

}  // namespace blockrun::blocks
