// The diagram between the compile passes (engine/compile/compiler.cpp runs them in order):
//   flatten (flatten.cpp)     subsystems expanded, parameters resolved, blocks constructed,
//                             sample times in whole steps (sample_time.cpp), links resolved to
//                             each input's source block and port;
//   sort (sort.cpp)           the execution order by direct feedthrough, algebraic loops refused;
//   rates (rates.cpp)         the solver, and which blocks are continuous-rate (docs/diagram-format.md#31-continuous-time);
//   sizes (sizes.cpp)         every output's size, driven by the graph;
//   allocate (arena.cpp)      one arena for every signal, inputs bound to their sources, the
//                             Program assembled in execution order.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/small_vector.hpp"

namespace blockrun {

// A sample time in whole base steps: the block hits at k >= offset with (k - offset) % period == 0.
struct SampleTime {
  long period = 1;
  long offset = 0;
};

// One real block (not Subsystem, Inport or Outport) of the flattened diagram.
struct FlatBlock {
  std::unique_ptr<Block> block;
  std::string path;  // "jac/inv"
  std::string type;
  SampleTime sample;
  bool sample_given = false;     // a sample_time of its own or from an enclosing Subsystem
  bool continuous_rate = false;  // set by the rates pass
  // Per input: (flat block, its output port); per output, its size, set by the sizes pass. Kept
  // in place for the usual few ports (a diagram's blocks are not two allocations more each).
  SmallVector<std::pair<int, int>, 3> sources;
  SmallVector<Size, 2> output_sizes;

  // Where the block is written: its parameters keep it (one copy per block, not one per pass).
  const Where& where() const { return block->params().where(); }
};

// An enabled subsystem (docs/diagram-format.md#48-simulinks-common-blocks): the flat blocks [gate, end), its EnableGate first, then the
// blocks inside it (nested subsystems' too), then its HeldOutports (engine/compile/enabled.hpp). The sort
// keeps them consecutive, so that the step loop skips them with one test.
struct FlatGroup {
  int gate = -1;
  int end = 0;
  int parent = -1;     // the enclosing enabled subsystem's group, or -1
  bool reset = false;  // on_enable: "reset" (states back to their initial values when enabled again)
  // A triggered subsystem (docs/diagram-format.md#events): its gate is a TriggerGate, and the
  // group runs once at each trigger event (and only while `enable` > 0 when it has one).
  std::optional<Crossing> trigger;
  bool enable = true;  // false: a triggered subsystem without an enable port
};

struct FlatDiagram {
  std::vector<FlatBlock> blocks;  // in listing order, subsystems' blocks where the subsystem is listed
  std::vector<FlatGroup> groups;  // enclosing ones before the ones they hold
};

}  // namespace blockrun
