// Running the real blockrun program from the command-line tests: one way to start it in a folder,
// under shell limits, with its output and exit status kept.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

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

// `blockrun ARGS` started (not waited for) in the folder `where`, as a child of this process with
// SIGINT and SIGTERM at their default actions, stdout and stderr going to files in `scratch`, and
// files it writes limited to `file_size_limit` bytes (0: no limit) through setrlimit: a full
// disk, as tests can make one. With `sigint_ignored`, SIGINT is ignored instead, as a shell
// starts its background jobs. finish_blockrun waits for it.
inline pid_t start_blockrun(const fs::path& where, const std::vector<std::string>& args, const fs::path& scratch,
                            rlim_t file_size_limit = 0, bool sigint_ignored = false) {
  const std::string out = (scratch / "stdout.txt").string(), err = (scratch / "stderr.txt").string();
  const std::string binary = kBinary.string(), folder = where.string();
  std::vector<char*> argv = {const_cast<char*>(binary.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The child: only async-signal-safe calls until exec.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigaction(SIGINT, &default_action, nullptr);
  sigaction(SIGTERM, &default_action, nullptr);
  if (sigint_ignored) {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGINT, &ignore, nullptr);
  }
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  if (file_size_limit > 0) {
    const struct rlimit limit = {file_size_limit, file_size_limit};
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  const int in = open("/dev/null", O_RDONLY), o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
            e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in < 0 || o < 0 || e < 0 || chdir(folder.c_str()) != 0) _exit(126);
  dup2(in, 0);
  dup2(o, 1);
  dup2(e, 2);
  execv(argv[0], argv.data());
  _exit(127);
}

inline Outcome finish_blockrun(pid_t pid, const fs::path& scratch) {
  int raw = 0;
  Outcome o;
  if (waitpid(pid, &raw, 0) == pid) {
    if (WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) o.signal = WTERMSIG(raw);
  }
  o.out = read_text(scratch / "stdout.txt");
  o.err = read_text(scratch / "stderr.txt");
  return o;
}

}  // namespace blockrun::test::cli
