// What the blocks that watch zero-crossing functions share (docs/diagram-format.md#events):
// how a function's name says which element it watches.
#pragma once

#include <string>

namespace blockrun::blocks {

// Element e (from 0) of a signal called `name` that has n elements, as a zero-crossing function's
// name says it: "u" for a scalar, "u(2)" for a vector (from 1, MATLAB's linear index).
inline std::string element_name(const std::string& name, long e, long n) {
  return n == 1 ? name : name + "(" + std::to_string(e + 1) + ")";
}

}  // namespace blockrun::blocks
