// MAT-files (MATLAB's data files) through Debian's matio: the only code of blockrun that talks to
// matio, kept to an adapter. Reading opens levels 4, 5, 7 (level 5 with compressed elements) and
// 7.3 (HDF5) and hands a variable over as a small tree (real double matrices, 1 x 1 structs of
// fields, anything else described for messages); checking what the tree means is the reader's
// job (FromWorkspace). Writing writes a log as Simulink's "structure with time" (level 5).
// matio's own messages are caught and put into the Error, never printed.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace blockrun::matfile {

// A variable (or a struct field) as read.
struct Value {
  enum class Kind { Matrix, Struct, Other };
  Kind kind = Kind::Other;
  std::string what;          // for messages: "a 100 x 3 double matrix", "a 1 x 4 int32 array", "a 1 x 1 struct"
  Eigen::MatrixXd matrix;    // Kind::Matrix: a real, full, 2-D double matrix
  std::vector<std::string> field_names;  // Kind::Struct (a 1 x 1 struct), in the file's order
  std::vector<Value> fields;

  const Value* field(const std::string& name) const;  // nullptr when there is none
};

// A MAT-file opened for reading. Every failure is an Error naming the file.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& path);  // refuses a file that is not a MAT-file
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::vector<std::string>& variables() const { return names_; }
  std::string level() const;  // "4", "5" (also 7: level 5 with compression), "7.3"
  Value read(const std::string& name) const;

 private:
  std::filesystem::path path_;
  void* mat_ = nullptr;  // mat_t*
  std::vector<std::string> names_;
};

// A valid MATLAB variable name for a log's name (the sink's path joined by dots), the way
// MATLAB's matlab.lang.makeValidName makes one: every character that is not a letter, a digit
// or '_' becomes '_', a name that does not start with a letter gets an 'x' in front, and the
// name is cut at 63 characters (namelengthmax). "arm.log_q" -> "arm_log_q".
std::string variable_name(const std::string& log_name);

// Writes `log` (rows of [t, values...], as Log::matrix gives it) to `path`, a level-5 MAT-file
// holding one variable `variable` in Simulink's structure with time:
//   time (N x 1), signals.values (N x n), signals.dimensions (n), signals.labels (1 x n cell of
//   char), blockName (char).
void write_structure_with_time(const std::filesystem::path& path, const std::string& variable,
                               const Eigen::Ref<const Eigen::MatrixXd>& log, const std::vector<std::string>& labels,
                               const std::string& block_name);

// Writes named double matrices, and lists of names as n x 1 cell arrays of char, as the variables
// of one level-5 MAT-file (a linear model's A, B, C, D, states, inputs, outputs).
void write_variables(const std::filesystem::path& path, const std::vector<std::pair<std::string, Eigen::MatrixXd>>& matrices,
                     const std::vector<std::pair<std::string, std::vector<std::string>>>& names);

}  // namespace blockrun::matfile
