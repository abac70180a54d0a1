// Running the real blockrun program from the command-line tests: one way to start it in a folder,
// under shell limits, with its output and exit status kept.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/support.hpp"

namespace blockrun::test::cli {

namespace fs = std::filesystem;

inline const fs::path kBinary = fs::path(BLOCKRUN_BINARY_DIR) / "blockrun";
inline const fs::path kSource = fs::path(BLOCKRUN_SOURCE_DIR);

#if defined(BLOCKRUN_SANITIZE) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;  // ASan and TSan reserve terabytes of address space: no ulimit -v
#else
inline constexpr bool kSanitized = false;
#endif

// `s` quoted for the shell.
inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

struct Outcome {
  int status = -1;  // the exit status, or -1 when a signal ended it
  int signal = 0;   // the signal that ended it, or 0
  std::string out, err;
};

// `blockrun ARGS` (ARGS already quoted) in the folder `where`, after `limits` (shell ulimit
// commands, or ""), with stdout and stderr kept in `scratch`; stdin is empty.
inline Outcome run_blockrun_in(const fs::path& where, const std::string& args, const fs::path& scratch,
                               const std::string& limits = "") {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = "cd " + quote(where.string()) + " && " + (limits.empty() ? "" : limits + " && ") + "exec " +
                              quote(kBinary.string()) + " " + args + " >" + quote(out.string()) + " 2>" +
                              quote(err.string()) + " </dev/null";
  const int raw = std::system(command.c_str());
  Outcome o;
  if (raw != -1 && WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  if (raw != -1 && WIFSIGNALED(raw)) o.signal = WTERMSIG(raw);
  o.out = read_text(out);
  o.err = read_text(err);
  return o;
}

}  // namespace blockrun::test::cli
