// The one error type of blockrun: what went wrong, where, and what was probably meant.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace blockrun {

// Where something is: any field may be empty. Printed compiler-style:
//   diagram.json:12:5: block 'err' (Sum): input 'in2': <message>
struct Where {
  std::string file;       // the diagram or data file
  int line = 0;           // 1-based; 0 = unknown
  int column = 0;         // 1-based; 0 = unknown
  std::string block;      // the block's path, "jac/inv"
  std::string type;       // the block's type, "Sum"
  std::string port;       // "in2"
  std::string parameter;  // "signs"
  std::string field;      // a JSON path or another field name, when no block applies

  std::string str() const;  // "file:line:col: block 'b' (T): port 'p': parameter 'x'"
  static Where in_file(std::string file, int line = 0, int column = 0) {
    Where w;
    w.file = std::move(file);
    w.line = line;
    w.column = column;
    return w;
  }
};

// Thrown for every refusal (exit 2) and every run-time failure (exit 1).
class Error : public std::runtime_error {
 public:
  enum class Kind { Refused, RunFailed };

  Error(std::string message, Where where = {}, std::string hint = {}, Kind kind = Kind::Refused);

  const std::string& message() const { return message_; }
  const Where& where() const { return where_; }
  const std::string& hint() const { return hint_; }
  Kind kind() const { return kind_; }

  // Copies with more context filled in where it is still empty (used as an error travels up).
  Error with_block(std::string block, std::string type) const;
  Error with_where(const Where& outer) const;  // fills every empty field from outer

 private:
  static std::string compose(const std::string& message, const Where& where, const std::string& hint);
  std::string message_;
  Where where_;
  std::string hint_;
  Kind kind_;
};

// The exit statuses of blockrun (docs/diagram-format.md#exit-status), for any program on the
// library: 0 success, 1 a failure during a run (or a sweep with failed cases), 2 a refusal.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitRefused = 2;

// The exit status of a program that stops for `e`.
int exit_status(const class Error& e);

// The run-time failure of a block at a step (exit status 1).
inline Error run_error(std::string message, Where where = {}) {
  return Error(std::move(message), std::move(where), {}, Error::Kind::RunFailed);
}

// A file a run could not write (a full disk, a file-size limit, no permission): "FILE: cannot
// write <what>: No space left on device", errno's text as the reason (0: the write failed without
// one), a run failure (exit 1, docs/diagram-format.md#6-running-blockrun).
Error write_failure(const std::string& file, const std::string& what, int error_number);

// What an exception says, in words for a user: an Error's own text; for the standard library's
// exceptions what happened without their names ("out of memory" for std::bad_alloc, "cannot
// create directories 'out/x': Permission denied" for a filesystem error). A caller adds what it
// was doing.
std::string exception_text(const std::exception& e);

// "24000000024 bytes (22.4 GiB)": a size in bytes, exactly and roughly.
std::string bytes_text(double bytes);

// Optimal string alignment distance, for "did you mean": insertions, deletions, substitutions and
// swaps of two neighbouring letters ("ode54" -> "ode45") each count one edit; case is ignored.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `word` if it is near enough to be a likely typo, else "". Of candidates
// at one distance, the one with more of word's letters wins ("ode54": ode45, its letters swapped,
// rather than ode4, one letter dropped), then the first.
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

// "did you mean 'x'?" or, when nothing is near, "expected one of: a, b, c" (empty if no candidates).
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// The shortest text that reads back as x, written out between 1e-4 and 1e15 and with an exponent
// elsewhere: "0.1", "1", "200000", "1.5e-07", "1e+20".
std::string number_text(double x);

// `text` without its leading and trailing spaces, tabs and carriage returns.
std::string trim(std::string_view text);

// "a, b, c"
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

}  // namespace blockrun
