// Block parameters: what a block type declares (ParamSpec) and what a block instance receives
// once the diagram's values, `$NAME`s and expressions are resolved (Params).
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/error.hpp"
#include "engine/small_vector.hpp"

namespace blockrun {

using Json = nlohmann::ordered_json;

enum class ParamKind {
  Number,      // a scalar
  Vector,      // a column vector (a scalar is a 1-vector)
  Matrix,      // a scalar, a vector (array) or a matrix (array of arrays, row by row)
  Integer,     // a whole number
  Bool,        // true / false
  String,      // any string
  Choice,      // one string of a fixed set
  StringList,  // an array of strings
  Definition,  // the name of an entry of one of the diagram's definition sections (a robot of
               // "robots": Registry::add_definitions), looked up outwards through subsystems
  Json,        // raw JSON, interpreted by the block (Subsystem's diagram and parameters)
};

std::string to_string(ParamKind kind);

// One parameter a block type declares: name, kind, default, one-line doc. The same declaration
// feeds the engine, `--describe`, `--schema` and the error messages.
struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Number;
  std::optional<Json> default_value;  // none: required, unless `optional`
  std::string doc;
  std::vector<std::string> choices;   // for Choice
  bool allow_inf = false;             // only limits take "inf"
  bool optional = false;              // may be left out, with no default (a limit that is no limit)
  std::string section, entry;         // for Definition: the section it names an entry of, and what one is

  static ParamSpec number(std::string name, Json default_value, std::string doc);
  static ParamSpec vector(std::string name, Json default_value, std::string doc);
  static ParamSpec matrix(std::string name, Json default_value, std::string doc);
  static ParamSpec integer(std::string name, Json default_value, std::string doc);
  static ParamSpec boolean(std::string name, bool default_value, std::string doc);
  static ParamSpec string(std::string name, Json default_value, std::string doc);
  static ParamSpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
                          std::string doc);
  static ParamSpec strings(std::string name, Json default_value, std::string doc);
  // The name of an entry of the diagram's section `section` ("robots"), one `entry` ("robot").
  static ParamSpec definition(std::string name, std::string section, std::string entry, std::string doc);
  static ParamSpec json(std::string name, Json default_value, std::string doc);

  ParamSpec& required() { default_value.reset(); optional = false; return *this; }
  ParamSpec& may_be_absent() { default_value.reset(); optional = true; return *this; }
  ParamSpec& limit() { allow_inf = true; return *this; }
};

// A named entry of one of a diagram's definition sections (the robotics library's "robots",
// registered with Registry::add_definitions), as the diagram gives it: what a Definition parameter
// receives. The library that registered the section turns it into what it stands for (a robot).
// Shared (std::shared_ptr<const Definition>) by the diagram and every block that names it.
struct Definition {
  std::string section;  // the diagram's key: "robots"
  std::string entry;    // what one entry is, in messages: "robot"
  std::string name;     // its name in the section: "scara"
  Json value;           // its JSON object (read from its file when the diagram names one)
  std::string source;   // where it was defined, for messages: a file, or "diagram.json:12 (robots.scara)"
  // Where each member of the value is written (in the diagram, or in the definition's file), so
  // that a refusal of what the definition says ("tip_link": a link the URDF lacks) points there.
  std::map<std::string, Where> written;
};

// The values a block instance receives, resolved and typed. Every getter throws an Error that
// names the block and the parameter if the parameter has no value.
class Params {
 public:
  using Value = std::variant<Eigen::MatrixXd, long, bool, std::string, std::vector<std::string>,
                             std::shared_ptr<const Definition>, Json>;

  Params() = default;
  Params(std::string block, std::string type, Where where);
  // The block's place with its path and type: where.block, where.type (moved in once, not copied).
  explicit Params(Where&& where);
  // The same from a place that names no block yet (a file, line and column), the path and type
  // made in place.
  Params(Where&& place, std::string_view block, std::string_view type);

  bool has(std::string_view name) const;    // given, or has a default
  bool given(std::string_view name) const;  // written in the diagram

  const Eigen::MatrixXd& matrix(std::string_view name) const;
  double number(std::string_view name) const;
  Eigen::VectorXd vector(std::string_view name) const;
  long integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& string(std::string_view name) const;
  const std::vector<std::string>& strings(std::string_view name) const;
  const Definition& definition(std::string_view name) const;
  const Json& json(std::string_view name) const;

  // An error located at the parameter (file, line, block, parameter).
  Error error(std::string_view name, std::string message, std::string hint = {}) const;
  // An error located at the block.
  Error block_error(std::string message, std::string hint = {}) const;

  // A path written in the diagram, resolved against the diagram file's folder.
  std::string resolve_path(const std::string& path) const;

  const std::string& block() const { return data_->where.block; }
  const std::string& type() const { return data_->where.type; }
  const Where& where() const { return data_->where; }
  // Every parameter as JSON, by name: {"value": ..., "given": bool} (a definition as {entry: its
  // name, "source": where it was defined}, a matrix as nested arrays or a number).
  Json to_json() const;
  // The same values, bit for bit, and the same ones given (a compiled diagram re-set with new
  // parameters remakes only the blocks whose values changed: engine/compile/program.hpp).
  bool same_values(const Params& other) const;

  // Filled by the engine while it resolves a block's parameters.
  void set(const std::string& name, Value value, bool given, const Where& where);
  void set(const std::string& name, Value value, bool given, int line, int column);
  void set_base_dir(std::string dir) { mutable_data().base_dir = std::move(dir); }
  void reserve(std::size_t count) { mutable_data().entries.reserve(count); }  // room for `count` set()s

 private:
  struct Entry {
    Value value;
    bool given = false;
    int line = 0, column = 0;  // where it is written (the block's own place gives the rest)
  };
  // Shared by copies (a block keeps its parameters, the engine its own), and copied only when
  // one of them is changed, so a copy costs a count, not a map.
  struct Data {
    Data() = default;
    explicit Data(Where&& w) : where(std::move(w)) {}
    // The strings made in place (an assignment from a view took libstdc++'s slow path).
    Data(Where&& place, std::string_view block, std::string_view type)
        : where{.file = std::move(place.file), .line = place.line, .column = place.column,
                .block = std::string(block), .type = std::string(type), .port = std::move(place.port),
                .parameter = std::move(place.parameter), .field = std::move(place.field)} {}
    Where where;  // the block's: its path and type too
    std::string base_dir;
    // By name, sorted: a block has a handful, so a list rather than a tree node (and an
    // allocation) per parameter, and up to two (two block types in three) kept in place, with no
    // allocation of their own (four made a diagram of 100,000 blocks 9% larger in memory).
    SmallVector<std::pair<std::string, Entry>, 2> entries;
    const Entry* find(std::string_view name) const;
  };
  Data& mutable_data();
  const Entry& entry(std::string_view name) const;
  template <class T>
  const T& get(std::string_view name, const char* what) const;

  std::shared_ptr<Data> data_ = std::make_shared<Data>();
};

}  // namespace blockrun
