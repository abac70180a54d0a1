// A block's `sample_time` as written to whole base steps (docs/diagram-format.md#3-time-and-execution-order).
#pragma once

#include "engine/compile/flat_diagram.hpp"
#include "engine/load/json_source.hpp"
#include "engine/compile/parameter_scope.hpp"

namespace blockrun {

// `period` or `[period, offset]` (numbers or expressions in `scope`), each a whole multiple of dt
// and 0 <= offset < period; refused otherwise, at `where`, with the nearest whole multiple.
SampleTime sample_time_in_steps(const Json& written, const ParameterScope& scope, double dt, const Where& where);

}  // namespace blockrun
