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
// time and any other malformed content are refused with file:line:column. Its "inputs" are read
// by read_op_inputs.
OperatingPoint read_op_file(const std::string& file, const Simulator& simulator);

// One of op.json's "inputs" (a trim's free inputs): a constant perturbation added at that signal
// for the whole run (docs/diagram-format.md#operating-points).
struct OpInput {
  std::string point;           // "BLOCK.PORT" as written
  std::vector<double> values;  // one per element of the signal
  Where where;                 // the file's entry
};

// op.json's "inputs", before the diagram is compiled (none when the file has none); refuses
// "inputs" that are not an object of arrays of numbers, with file:line:column.
std::vector<OpInput> read_op_inputs(const std::string& file);

// Adds them to options.file_input_points, to be compiled in as input points.
void add_op_input_points(CompileOptions& options, const std::vector<OpInput>& inputs);

// Sets each one's input point to its values in a program compiled with them (add_op_input_points),
// from then on for every run; refuses a wrong number of values, where the file gives them.
void apply_op_inputs(Program& program, const std::vector<OpInput>& inputs);

}  // namespace blockrun
