// Operating points on file, op.json (docs/diagram-format.md#operating-points): the diagram's state
// at a grid time, every block with state by its dotted path, written by `--save-op T` and read by
// `--op FILE`.
#pragma once

#include <filesystem>
#include <string>

#include "engine/error.hpp"
#include "engine/run/simulator.hpp"

namespace blockrun {

// A block's name in op.json: its path joined by dots ("arm.joint1"), as its log's.
std::string op_name(const ProgramBlock& block);

// The step k whose grid time t_start + k*dt is t (to within 1e-9 of dt). Refuses a time that is
// none (naming the two nearest) and one outside t_start..t_final, saying where t was given.
long grid_step(const Program& program, double t, const Where& where);

// op.json's text: {"blockrun_op": 1, "t": T, "states": {"<path>": [values], ...}}, every block
// with state in execution order, each double written so that it reads back to the same bits.
std::string op_json(const Simulator& simulator, const OperatingPoint& op);

// Writes DIR/op.json; a write that fails is a run failure naming the file.
std::filesystem::path write_op_file(const std::filesystem::path& dir, const Simulator& simulator, const OperatingPoint& op);

// Reads op.json for the simulator's diagram: a block missing keeps its initial state; an unknown
// block (with the near name), one without state, a wrong number of values, a `t` that is no grid
// time and any other malformed content are refused with file:line:column.
OperatingPoint read_op_file(const std::string& file, const Simulator& simulator);

}  // namespace blockrun
