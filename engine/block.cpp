#include "engine/block.hpp"

#include <cstdio>

namespace blockrun {

void SizeContext::expect_input(int i, Size expected, std::string_view why) const {
  const Size got = input(i);
  if (got == expected) return;
  throw input_error(i, "is " + got.str() + ", expected " + expected.str() + (why.empty() ? "" : " (" + std::string(why) + ")"));
}

int Block::add_input(std::string name, bool feedthrough) {
  inputs_.push_back({PortDecl{std::move(name), feedthrough}, {}});
  return input_count() - 1;
}

int Block::add_output(std::string name) {
  outputs_.push_back({PortDecl{std::move(name), false}, {}, false});
  return output_count() - 1;
}

int Block::add_state_output(std::string name) {
  outputs_.push_back({PortDecl{std::move(name), false, true}, {}, false});
  return output_count() - 1;
}

Size Block::elementwise_size(const SizeContext& sizes, std::string_view hint) const {
  int first = -1;  // the first input that is not 1x1: it sets the size
  for (int i = 0; i < input_count(); ++i) {
    const Size s = sizes.input(i);
    if (s.is_scalar()) continue;
    if (first < 0) {
      first = i;
      continue;
    }
    const Size f = sizes.input(first);
    if (s != f)
      throw sizes.input_error(i, "is " + s.str() + " (from " + sizes.source_of(i) + ") but " + input_port(first).name +
                                     " is " + f.str() + " (from " + sizes.source_of(first) + ")",
                              std::string(hint));
  }
  return first < 0 ? Size{1, 1} : sizes.input(first);
}

Error Block::run_failure(const Step& step, const std::string& message) const {
  // The time as the shortest text that reads back as it (docs/diagram-format.md#exit-status).
  Where where;
  where.block = path();
  where.type = type();
  return run_error(message + " at step " + std::to_string(step.k) + " (t = " + number_text(step.t) + ")", where);
}

std::string Block::zero_crossing_name(int i) const {
  // Appended, not "g" + std::to_string(...): GCC 12 reports a false overflow in that operator+.
  std::string name(1, 'g');
  name += std::to_string(i + 1);
  return name;
}

}  // namespace blockrun
