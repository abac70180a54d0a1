// Loading: a diagram file to a Model, what the user wrote, checked field by field (docs/diagram-format.md#1-a-diagram-file).
// Subsystems stay nested here; compiling flattens them.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/load/json_source.hpp"
#include "engine/name_index.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun {

struct Diagram;

struct DiagramBlock {
  std::string name;
  std::string type;
  std::string comment;
  // As written (an object, or null when absent), for a model built by hand and for the structure
  // blocks (a Subsystem, an Inport, an Outport), which the compiler reads as JSON. A Subsystem's
  // inline diagram is not copied here: the loader reads it in place, into `subsystem`. Every
  // other block loaded from a file keeps its params in its diagram's document, at `params_node`,
  // and this stays null: Diagram::params_of gives a block's params as JSON either way.
  Json params;
  std::uint32_t params_node = JsonDocument::kNoNode;
  std::optional<Json> sample_time;   // as written
  // Every NAME of a $NAME its params and sample time write (alone or in an expression), once
  // each: which parameters of its diagram its values depend on (Program::set_parameters).
  std::vector<std::string> names_used;
  std::uint32_t node = JsonDocument::kNoNode;  // the block object's node in its document (for messages)
  std::shared_ptr<const Diagram> subsystem;  // a Subsystem's inner diagram

  // An Inport's or Outport's port name on its subsystem: its `port` parameter, or its own name.
  const std::string& port_name() const;
};

struct PortRef {
  std::string text;  // as written: "err.in2"
  std::size_t block_index = 0;  // the block's position in its diagram's blocks (set by the loader)
  std::uint32_t node = JsonDocument::kNoNode;  // where it is written
  std::uint32_t block_length = 0;              // "err": text up to the dot, or all of it

  std::string_view block() const { return std::string_view(text).substr(0, block_length); }
  // A name, a 1-based number, or "" for the block's only port on that side.
  std::string_view port() const {
    return block_length < text.size() ? std::string_view(text).substr(block_length + 1) : std::string_view();
  }
};

// A link's 'to' ends, in the order written: the usual single one kept in place (no allocation
// per link), several in a vector.
class LinkEnds {
 public:
  void reserve(std::size_t count) {
    if (count > 1) many_.reserve(count);
  }
  void push_back(PortRef end) { emplace_back() = std::move(end); }
  // A new end, last, for the caller to fill.
  PortRef& emplace_back() {
    ++count_;
    if (count_ == 1) return one_;
    if (count_ == 2) many_.push_back(std::move(one_));
    return many_.emplace_back();
  }
  const PortRef* begin() const { return count_ > 1 ? many_.data() : &one_; }
  const PortRef* end() const { return begin() + count_; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const PortRef& operator[](std::size_t i) const { return begin()[i]; }

 private:
  PortRef one_;
  std::vector<PortRef> many_;
  std::size_t count_ = 0;
};

struct DiagramLink {
  PortRef from;
  LinkEnds to;
  std::uint32_t node = JsonDocument::kNoNode;
};

struct SimulationSettings {
  double dt = 0;
  double t_final = 0;
  double t_start = 0;
  std::uint64_t seed = 0;  // the run's seed for random sources (docs/diagram-format.md#41-sources)
  std::string solver = "auto";    // docs/diagram-format.md#31-continuous-time: auto, discrete, ode1, ode2, ode4, ode45, cvode
  std::optional<double> rtol, atol, max_step;  // as written (only the variable-step solvers take them)
  Where solver_where, tolerance_where;         // where they are written, for later refusals
  // docs/diagram-format.md#events: locate discontinuities (ode45 and cvode only; written
  // explicitly with another solver it is refused), and how many events may follow each other
  // less than 1e-9*max(1, |t|) apart before the run stops as chattering.
  bool zero_crossing = true;
  long max_consecutive_events = 1000;
  // docs/diagram-format.md#algebraic-loops: "error" refuses a loop of direct-feedthrough paths,
  // "solve" solves each by Newton's method at every evaluation.
  bool solve_algebraic_loops = false;
};

struct Diagram {
  std::shared_ptr<const JsonDocument> document;  // the file this diagram is written in
  std::string pointer;                            // the diagram object's pointer ("" at the top)
  std::uint32_t node = JsonDocument::kNoNode;     // and its node
  std::string file;                               // the file, for messages
  std::string base_dir;                           // relative paths resolve from here
  std::string name;
  std::string description;
  std::optional<SimulationSettings> simulation;      // the top-level diagram only
  Json parameters = Json::object();               // name -> value as written (in order)
  // The entries of the definition sections the registry knows (Registry::add_definitions: the
  // robotics library's "robots"), section by section in the order written.
  std::vector<std::shared_ptr<const Definition>> definitions;
  std::vector<DiagramBlock> blocks;
  std::vector<DiagramLink> links;
  NameIndex block_index;  // name -> position in blocks (filled by the loader)

  // Where something at a pointer relative to this diagram is written.
  Where where(const std::string& relative_pointer = "") const;
  // Where the value at a node of this diagram's document is written; with keys, where its member
  // (or element) keys[0] is, that one's keys[1], and so on, as far as they exist. Constant time
  // per key, so the loader and the compiler can say where each block is without building pointers.
  Where where_of(std::uint32_t node, std::initializer_list<std::string_view> keys = {}) const;
  // The block of that name, or null (constant time through block_index once it is filled).
  const DiagramBlock* find_block(std::string_view name) const;
  // One of this diagram's blocks' params as written, as JSON (an object, or null when absent),
  // wherever the block keeps them (DiagramBlock::params).
  Json params_of(const DiagramBlock& block) const;
  std::vector<std::string> block_names() const;
};

// Reads one entry of a definition section as a diagram holds it: `value` as written (an object, or
// the path of a JSON file or of a file in one of the section's own formats), `base_dir` the folder
// of the file it is written in, `where` where it is written and `member_where(key)` where its
// member `key` is (both may be empty Wheres, for entries written nowhere, such as a test's).
Definition read_definition(const DefinitionSection& section, const std::string& name, const Json& value,
                           const std::string& base_dir, const Where& where,
                           const std::function<Where(const std::string& key)>& member_where);

// Loads and checks a top-level diagram file (and every subsystem it holds, inline or by path).
std::shared_ptr<const Diagram> load_diagram(const std::string& path, const Registry& registry);
// The same from text already in memory (`file` names it in messages and sets the base folder).
std::shared_ptr<const Diagram> load_diagram_text(const std::string& text, const std::string& file,
                                                      const Registry& registry);

}  // namespace blockrun
