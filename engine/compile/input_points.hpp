// Input points of a linearization or a trim (docs/diagram-format.md#linearization-and-trim): a
// perturbation du added to the signal that leaves BLOCK.PORT, wherever it goes. Compiling with
// CompileOptions::input_points puts one InputPoint after that port and feeds its readers from it
// instead; the analysis writes du (zero by default, so the run is the diagram's own). Like the
// blocks of engine/compile/enabled.hpp, it is the engine's own, not in the registry.
#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"

namespace blockrun {

struct FlatDiagram;
class Program;

// A signal named on the command line: "BLOCK.PORT" or "BLOCK" (its first output), the block by
// its path with dots or slashes ("arm.plant.q" or "arm/plant.q").
struct SignalPoint {
  std::string block;  // the block's path, "arm/plant"
  int port = 0;
  std::string name;   // as reports print it: "arm.plant.q"
};

// out = in + du, of any size (direct feedthrough).
class InputPoint final : public Block {
 public:
  explicit InputPoint(const Params& params) : Block(params) {
    add_input("in");
    add_output("out");
  }
  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  // The perturbation, one value per element of the signal (column-major), zero until set; once
  // set (after compile, an operating point's inputs) it is kept from run to run.
  std::vector<double>& du() { return du_; }
  const std::vector<double>& du() const { return du_; }
  // The signal's elements (once sizes are known): the size du must have.
  int element_count() const;

 private:
  std::vector<double> du_;
};

// The InputPoint block's path for a point: "<block>#du.<port>" (no diagram block has a '#').
std::string input_point_path(const SignalPoint& point);

// Resolves `text` against the flat diagram's blocks and their output ports; refuses an unknown
// block or port with the nearest name (`option` says where it was given, "--input").
SignalPoint find_signal_point(const FlatDiagram& diagram, const std::string& text, const std::string& option);
// The same against a compiled program (output points are measured there).
SignalPoint find_signal_point(const Program& program, const std::string& text, const std::string& option);
// The same, refusing with `where` (an operating-point file's entry).
SignalPoint find_signal_point(const Program& program, const std::string& text, const Where& where);

// Inserts one InputPoint per point (each point once: a repeated one is refused), rewiring every
// input the signal fed. A signal inside an enabled or triggered subsystem is refused. `points`
// come from the command line (refused as --input), `file_points` from an operating point's
// "inputs" (refused where the file names them); a file point that is also among `points` is
// that one point.
void insert_input_points(FlatDiagram& diagram, const std::vector<std::string>& points,
                         const std::vector<std::pair<std::string, Where>>& file_points, double dt);

// The InputPoint a compiled program holds for `point` (compiled with it among input_points), or null.
InputPoint* find_input_point(Program& program, const SignalPoint& point);

}  // namespace blockrun
