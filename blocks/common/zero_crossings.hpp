// What the blocks that watch zero-crossing functions share (docs/diagram-format.md#events):
// how a function's name says which element it watches.
#pragma once

#include <limits>
#include <string>

namespace blockrun::blocks {

// Element e (from 0) of a signal called `name` that has n elements, as a zero-crossing function's
// name says it: "u" for a scalar, "u(2)" for a vector (from 1, MATLAB's linear index).
inline std::string element_name(const std::string& name, long e, long n) {
  return n == 1 ? name : name + "(" + std::to_string(e + 1) + ")";
}

// A function that is exactly 0 where an event was located (Step::at_event): the solver stopped on
// its root, so the block takes the mode past it (the comparisons alone would keep the mode before
// it, and minor steps would keep that), and `side` (+1 or -1, 0 for none) says on which side of 0
// the function is since: until it leaves 0 it reads as just past 0 there, else the next major
// time would see it cross again, from 0 (docs/diagram-format.md#events).
inline double past_zero(double g, signed char side) {
  return g == 0 && side != 0 ? side * std::numeric_limits<double>::denorm_min() : g;
}

}  // namespace blockrun::blocks
