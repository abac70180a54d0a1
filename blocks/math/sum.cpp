#include "blocks/math/sum.hpp"

#include <string>
#include <type_traits>
#include <utility>

#include "blocks/common/elementwise.hpp"

namespace blockrun::blocks {

BlockInfo Sum::info() {
  return BlockInfo("Sum", "math",
                   "Adds and subtracts its inputs element by element: y = s1*u1 + s2*u2 + ... with "
                   "the signs s_i from `signs`, one input per sign. A 1x1 input beside larger inputs "
                   "is expanded (added to every element); the larger inputs must all have one size. "
                   "With a single input the block sums that input's elements into a 1x1 output "
                   "(\"-\": the negated sum), as Simulink's Sum does.")
      .param(ParamSpec::string("signs", "++",
                               "a string of + and -, one per input (\"+-\": y = in1 - in2); its length "
                               "sets the number of inputs"))
      .input("in1..inN", "u_i, one per sign; a 1x1 beside larger inputs is expanded")
      .output("out", "y = sum of s_i*u_i (1x1 with a single input: the signed sum of its elements)");
}

namespace {
// What was probably meant by a `signs` string that holds something else than + and -.
std::string signs_hint(const std::string& signs) {
  if (!signs.empty() && signs.find_first_not_of("0123456789") == std::string::npos && signs.size() < 4) {
    const int n = std::stoi(signs);
    if (n >= 1 && n <= 64) return "did you mean \"" + std::string(n, '+') + "\"?; a count of inputs is written as that many '+'";
  }
  if (signs.find('|') != std::string::npos) {
    std::string cleaned;
    for (char c : signs)
      if (c == '+' || c == '-') cleaned += c;
    if (!cleaned.empty()) return "did you mean \"" + cleaned + "\"?; Simulink's '|' spacer is not part of the format";
  }
  if (signs.find_first_of("*/") != std::string::npos) return "'*' and '/' belong to a Product block's `ops`";
  return "write one '+' or '-' per input, e.g. \"+-\"";
}
}  // namespace

Sum::Sum(const Params& params) : Block(params) {
  const std::string& signs = params.string("signs");
  if (signs.empty()) throw params.error("signs", "is empty: a Sum needs at least one input", "write one '+' or '-' per input, e.g. \"++\"");
  negative_.assign(signs.size(), false);
  expand_.assign(signs.size(), false);
  reserve_inputs(static_cast<int>(signs.size()));
  for (std::size_t i = 0; i < signs.size(); ++i) {
    const char c = signs[i];
    if (c != '+' && c != '-')
      throw params.error("signs", "\"" + signs + "\" has '" + std::string(1, c) + "' at position " + std::to_string(i + 1) +
                                      ": only '+' and '-' are allowed",
                         signs_hint(signs));
    negative_[i] = c == '-';
    add_input("in" + std::to_string(i + 1), /*feedthrough=*/true);
  }
  count_inputs_by({"signs", "add a '+' or '-' to `signs`"});
  add_output("out");
  declare_output_repeatable();
}

// Two or three inputs of one size, the usual Sums (an error e = xd - x, a feedforward
// v = xd_dot + K e, a PD law qdd_d + Kv e' + Kp e): one pass over plain arrays, with the same
// operations as the general loop ((-a) + b for "-+", then - c or + c).
namespace {
// y = ((+-a) +- b) +- c, element by element (c absent for two inputs), on ports that never
// overlap: N elements written out, or (N = 0) a loop over n, as the loops of
// blocks/common/elementwise.hpp. Bit i of Negative: sign i + 1 is '-'.
template <int Inputs, unsigned Negative, int N>
void signed_sum(const double* __restrict a, const double* __restrict b, const double* __restrict c, Eigen::Index n,
                double* __restrict y) {
  const Eigen::Index count = N > 0 ? N : n;
  for (Eigen::Index e = 0; e < count; ++e) {
    double v = (Negative & 1) ? -a[e] : a[e];
    v = (Negative & 2) ? v - b[e] : v + b[e];
    if constexpr (Inputs == 3) v = (Negative & 4) ? v - c[e] : v + c[e];
    y[e] = v;
  }
}
}  // namespace

template <int Inputs, unsigned Negative, int N>
void Sum::few_inputs_sum(Block& block, const Step&) {
  Sum& sum = static_cast<Sum&>(block);
  signed_sum<Inputs, Negative, N>(sum.in(0).data(), sum.in(1).data(), Inputs == 3 ? sum.in(2).data() : nullptr,
                                  sum.count_, sum.out(0).data());
}

// The loop for these signs and `count` elements (chosen_for_count): one pointer called, where a
// switch on the signs and then tests of the count would cost a jump table and the tests.
template <int Inputs, unsigned... Negatives>
Block::StepFunction Sum::few_inputs_sum_for(unsigned negative, Eigen::Index count,
                                            std::integer_sequence<unsigned, Negatives...>) {
  StepFunction chosen = nullptr;
  const auto choose = [&](auto sign_bits) {
    chosen = chosen_for_count(
        count, [](auto n) -> StepFunction { return &few_inputs_sum<Inputs, decltype(sign_bits)::value, n>; });
  };
  ((negative == Negatives ? choose(std::integral_constant<unsigned, Negatives>{}) : void()), ...);
  return chosen;
}

void Sum::infer_sizes(SizeContext& sizes) {
  const int n = input_count();
  if (n == 1) {
    sizes.input(0);  // any size; it only has to be known
    return sizes.set_output(0, {1, 1});
  }
  const Size y =
      elementwise_size(sizes, "Sum adds inputs of one size; only a 1x1 input is expanded to the others' size");
  for (int i = 0; i < n; ++i) expand_[i] = !(sizes.input(i) == y);
  count_ = y.count();
  unsigned negative = 0;
  bool expanded = false;
  for (int i = 0; i < n; ++i) {
    if (negative_[i]) negative |= 1u << i;
    expanded = expanded || expand_[i];
  }
  few_inputs_sum_ = expanded ? nullptr
                    : n == 2 ? few_inputs_sum_for<2>(negative, count_, std::make_integer_sequence<unsigned, 4>{})
                    : n == 3 ? few_inputs_sum_for<3>(negative, count_, std::make_integer_sequence<unsigned, 8>{})
                             : nullptr;
  sizes.set_output(0, y);
}

void Sum::output(const Step& step) {
  if (!few_inputs_sum_) return output_general();
  few_inputs_sum_(*this, step);
}

[[gnu::noinline]] void Sum::output_general() {
  auto y = out(0);
  const int n = input_count();
  if (n == 1) {
    const auto u = in(0);
    double s = 0;
    for (Eigen::Index i = 0; i < u.size(); ++i) s += u.data()[i];
    y(0, 0) = negative_[0] ? -s : s;
    return;
  }
  for (int i = 0; i < n; ++i) {
    const auto u = in(i);
    const bool negative = negative_[i];
    // Inputs of the output's size in plain loops, the same operations as y = u, y = -u, y += u
    // and y -= u on the matrices.
    const Eigen::Index count = y.size();
    double* const yd = y.data();
    const double* const ud = u.data();
    if (i == 0) {
      if (expand_[0])
        y.setConstant(negative ? -u(0, 0) : u(0, 0));
      else if (negative)
        for (Eigen::Index e = 0; e < count; ++e) yd[e] = -ud[e];
      else
        for (Eigen::Index e = 0; e < count; ++e) yd[e] = ud[e];
    } else if (expand_[i]) {
      y.array() += negative ? -u(0, 0) : u(0, 0);
    } else if (negative) {
      for (Eigen::Index e = 0; e < count; ++e) yd[e] -= ud[e];
    } else {
      for (Eigen::Index e = 0; e < count; ++e) yd[e] += ud[e];
    }
  }
}

}  // namespace blockrun::blocks
