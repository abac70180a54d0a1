#include "blocks/math/sum.hpp"

#include <string>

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
  for (std::size_t i = 0; i < signs.size(); ++i) {
    const char c = signs[i];
    if (c != '+' && c != '-')
      throw params.error("signs", "\"" + signs + "\" has '" + std::string(1, c) + "' at position " + std::to_string(i + 1) +
                                      ": only '+' and '-' are allowed",
                         signs_hint(signs));
    negative_.push_back(c == '-');
    add_input("in" + std::to_string(i + 1), /*feedthrough=*/true);
  }
  expand_.assign(signs.size(), false);
  count_inputs_by({"signs", "add a '+' or '-' to `signs`"});
  add_output("out");
  declare_output_repeatable();
}

// Two inputs of one size, the usual Sum (an error e = xd - x, a feedforward v = xd_dot + K e):
// one pass over plain arrays, with the same operations as the general loop ((-a) + b for "-+").
namespace {
// y = (+-a) + (+-b), element by element, on ports that never overlap: N elements written out, or
// (N = 0) a loop over n, as the loops of blocks/common/elementwise.hpp.
template <bool negative_a, bool negative_b, int N>
void signed_sum(const double* __restrict a, const double* __restrict b, Eigen::Index n, double* __restrict y) {
  const Eigen::Index count = N > 0 ? N : n;
  for (Eigen::Index e = 0; e < count; ++e) {
    const double left = negative_a ? -a[e] : a[e];
    y[e] = negative_b ? left - b[e] : left + b[e];
  }
}

// The loop for these signs and `count` elements (1 and 4 written out): one pointer called, where
// a switch on the signs and then tests of the count would cost a jump table and the tests.
template <bool negative_a, bool negative_b>
auto signed_sum_for(Eigen::Index count) {
  return count == 1   ? &signed_sum<negative_a, negative_b, 1>
         : count == 4 ? &signed_sum<negative_a, negative_b, 4>
         : count == 2 ? &signed_sum<negative_a, negative_b, 2>
                      : &signed_sum<negative_a, negative_b, 0>;
}

// Three inputs of the output's size (tau' = qdd_d + Kv Edot + Kp E): y = ((+-a) + (+-b)) + (+-c),
// element by element, the general loop's operations in its order; the signs a bit each in Signs
// (bit i: input i is subtracted).
using TripleSum = void (*)(const double* const* u, Eigen::Index n, double* y);

template <unsigned Signs, int N>
void signed_sum3(const double* const* __restrict u, Eigen::Index n, double* __restrict y) {
  const double* __restrict a = u[0];
  const double* __restrict b = u[1];
  const double* __restrict c = u[2];
  const Eigen::Index count = N > 0 ? N : n;
  for (Eigen::Index e = 0; e < count; ++e) {
    const double left = Signs & 1u ? -a[e] : a[e];
    const double two = Signs & 2u ? left - b[e] : left + b[e];
    y[e] = Signs & 4u ? two - c[e] : two + c[e];
  }
}

template <unsigned Signs>
TripleSum signed_sum3_for(Eigen::Index count) {
  return count == 1   ? &signed_sum3<Signs, 1>
         : count == 4 ? &signed_sum3<Signs, 4>
         : count == 2 ? &signed_sum3<Signs, 2>
                      : &signed_sum3<Signs, 0>;
}

TripleSum triple_sum_for(unsigned signs, Eigen::Index count) {
  switch (signs) {
    case 0: return signed_sum3_for<0>(count);
    case 1: return signed_sum3_for<1>(count);
    case 2: return signed_sum3_for<2>(count);
    case 3: return signed_sum3_for<3>(count);
    case 4: return signed_sum3_for<4>(count);
    case 5: return signed_sum3_for<5>(count);
    case 6: return signed_sum3_for<6>(count);
    default: return signed_sum3_for<7>(count);
  }
}
}  // namespace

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
  pair_sum_ = n != 2 || expand_[0] || expand_[1] ? nullptr
              : negative_[0] ? (negative_[1] ? signed_sum_for<true, true>(count_) : signed_sum_for<true, false>(count_))
                             : (negative_[1] ? signed_sum_for<false, true>(count_) : signed_sum_for<false, false>(count_));
  triple_sum_ = nullptr;
  if (n == 3 && !expand_[0] && !expand_[1] && !expand_[2]) {
    const unsigned signs = (negative_[0] ? 1u : 0u) | (negative_[1] ? 2u : 0u) | (negative_[2] ? 4u : 0u);
    triple_sum_ = triple_sum_for(signs, count_);
  }
  sizes.set_output(0, y);
}

void Sum::output(const Step&) {
  if (pair_sum_) return pair_sum_(in(0).data(), in(1).data(), count_, out(0).data());
  if (triple_sum_) {
    const double* const u[3] = {in(0).data(), in(1).data(), in(2).data()};
    return triple_sum_(u, count_, out(0).data());
  }
  output_general();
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
