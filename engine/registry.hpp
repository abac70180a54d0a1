// The registry of block types. The standard library fills one (blocks/library.hpp); a program
// embedding the engine adds its own types the same way.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/name_index.hpp"
#include "engine/params.hpp"

namespace blockrun {

// Subsystem, Inport and Outport are structure, not equations: the engine flattens them away.
enum class StructureRole { None, Subsystem, Inport, Outport };

struct PortDoc {
  std::string name;  // "in", or a rule such as "in1..inN"
  std::string doc;
};

// Everything known about a block type before any instance exists: the one declaration that the
// engine, `--describe`, `--schema` and the error messages read.
struct BlockInfo {
  std::string type;
  std::string family;  // sources, math, discrete, sinks, robotics, structure, or a user's own
  std::string doc;     // one paragraph, with the equations
  std::vector<ParamSpec> params;
  std::vector<PortDoc> inputs;
  std::vector<PortDoc> outputs;
  StructureRole role = StructureRole::None;
  std::function<std::unique_ptr<Block>(const Params&)> make;

  BlockInfo(std::string type, std::string family, std::string doc)
      : type(std::move(type)), family(std::move(family)), doc(std::move(doc)) {}
  BlockInfo& param(ParamSpec spec) { params.push_back(std::move(spec)); return *this; }
  BlockInfo& input(std::string name, std::string doc) { inputs.push_back({std::move(name), std::move(doc)}); return *this; }
  BlockInfo& output(std::string name, std::string doc) { outputs.push_back({std::move(name), std::move(doc)}); return *this; }
  BlockInfo& structure(StructureRole r) { role = r; return *this; }

  const ParamSpec* find_param(std::string_view name) const;
  std::vector<std::string> param_names() const;
};

// A block's name in another tool (Simulink's "Transfer Fcn", bdsim's FUNCTION) and what it is
// here, so that writing it as a type gets an answer rather than a near name.
struct ForeignName {
  std::string tool;  // "Simulink", "bdsim"
  std::string name;  // as that tool shows it: "Transfer Fcn", "INTEGRATOR_S"
  std::string type;  // blockrun's type, or "" when blockrun has none
  std::string note;  // how to use it here, or what to use instead; may be empty

  // "Simulink's 'Transfer Fcn' is blockrun's TransferFunction", "...; <note>", or
  // "... has no equivalent in blockrun: <note>".
  std::string hint() const;
};

// A section of named definitions a diagram may hold beside its blocks, registered by the library
// that gives them meaning (the robotics library's "robots"): the engine reads, checks and looks
// entries up by name (outwards through subsystems) without knowing what they stand for. An entry
// is an object written inline, or a string: the path of a JSON file holding the object, or of a
// file in a format of the section's own (`file_formats`).
struct DefinitionSection {
  std::string key;    // the diagram's key: "robots"
  std::string entry;  // what one entry is, in messages: "robot"
  std::string doc;    // one line, for --schema
  // Files the section's library reads itself, by extension: {".urdf", "urdf"} makes the entry
  // "r": "arm.urdf" the object {"urdf": "<its absolute path>"}.
  std::vector<std::pair<std::string, std::string>> file_formats;
  // Members that hold a path ("urdf"): made absolute against the folder of the file they are
  // written in (the diagram's, or the definition file's), as every path a file names.
  std::vector<std::string> path_members;
  // Refuses an entry that makes no sense (its errors name the definition); called once for each
  // entry of each diagram a compile meets. May be empty.
  std::function<void(const Definition&)> check;
};

class Registry {
 public:
  // Adds a block type; refuses a type name that is already taken.
  void add(BlockInfo info);
  // Adds a block class B that has `static BlockInfo info()` and a constructor B(const Params&).
  template <class B>
  void add() {
    BlockInfo info = B::info();
    info.make = [](const Params& params) -> std::unique_ptr<Block> { return std::make_unique<B>(params); };
    add(std::move(info));
  }

  const BlockInfo* find(const std::string& type) const;
  // The type, or an Error with unknown_type_hint's hint.
  const BlockInfo& get(const std::string& type) const;

  // Another tool's name for a block (the block library adds Simulink's and bdsim's: blocks/
  // foreign_names.cpp). Refuses a name given twice, and one that is a type of this registry.
  void add_alias_hint(std::string tool, std::string name, std::string type, std::string note = {});
  const std::vector<ForeignName>& alias_hints() const { return aliases_; }
  // What to say to an unknown type: another tool's name it is (matched as written, then ignoring
  // case, spaces, '-' and '_': "TransferFcn", "zero-order hold") with what it is here, else the
  // nearest type ("did you mean 'Gain'?").
  std::string unknown_type_hint(const std::string& type) const;
  // Type names in the order they were added.
  std::vector<std::string> types() const;
  const std::vector<BlockInfo>& all() const { return infos_; }

  // A section of definitions diagrams may hold; refuses a key given twice (a key the format has
  // already, "blocks" or "links", is refused by the loader).
  void add_definitions(DefinitionSection section);
  const std::vector<DefinitionSection>& definitions() const { return sections_; }
  const DefinitionSection* find_definitions(std::string_view key) const;

 private:
  std::vector<BlockInfo> infos_;
  NameIndex index_;  // type -> its place in infos_ (every block looks its type up)
  std::vector<ForeignName> aliases_;
  std::vector<DefinitionSection> sections_;
};

}  // namespace blockrun
