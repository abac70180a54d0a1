#include "blocks/pictures/external_programs.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/error.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

fs::path require_program(const std::string& program, const std::string& package, const std::string& why) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  throw Error(program + " is not installed (needed for " + why + "; not found on PATH)", {},
              "install it with `apt-get install " + package + "`");
}

TempDir::TempDir() {
  std::string pattern = (fs::temp_directory_path() / "blockrun-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("cannot make a temporary folder under " + fs::temp_directory_path().string());
  path_ = pattern;
  keep_ = std::getenv("BLOCKRUN_KEEP_TEMP") != nullptr;  // for looking at the scripts
}

TempDir::~TempDir() {
  if (keep_) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string last_lines(const fs::path& file, int count) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  const std::size_t from = lines.size() > static_cast<std::size_t>(count) ? lines.size() - count : 0;
  std::string out;
  for (std::size_t i = from; i < lines.size(); ++i) out += (out.empty() ? "" : "\n    ") + lines[i];
  return out;
}

// The shell command that runs `program` with `args` in `dir`, its output appended to `log`.
std::string command_line(const fs::path& program, const std::vector<std::string>& args, const fs::path& dir,
                         const fs::path& log) {
  std::string command = "cd " + shell_quote(dir.string()) + " && " + shell_quote(program.string());
  for (const auto& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  return command + " >>" + shell_quote(log.string()) + " 2>&1";
}

void check_status(int status, const fs::path& program, const fs::path& log, const std::string& what) {
  if (status == -1) throw Error("cannot start " + program.string() + " (for " + what + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string code = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status)) : "a signal";
    throw Error(program.filename().string() + " failed with " + code + " while drawing " + what + ":\n    " +
                last_lines(log, 6));
  }
}

fs::path log_of(const fs::path& program, const fs::path& dir) { return dir / (program.filename().string() + ".log"); }

}  // namespace

void run_program(const fs::path& program, const std::vector<std::string>& args, const fs::path& dir,
                 const std::string& what) {
  const fs::path log = log_of(program, dir);
  const int status = std::system((command_line(program, args, dir, log) + " </dev/null").c_str());
  check_status(status, program, log, what);
}

void pipe_to_program(const fs::path& program, const std::vector<std::string>& args, const fs::path& dir,
                     const std::string& what, const std::function<void(std::FILE* input)>& write) {
  const fs::path log = log_of(program, dir);
  std::FILE* input = ::popen(command_line(program, args, dir, log).c_str(), "w");
  if (!input) throw Error("cannot start " + program.string() + " (for " + what + ")");
  // A program that stops reading early fails with its own message, not by killing blockrun.
  struct sigaction ignore {}, saved {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &saved);
  try {
    write(input);
  } catch (...) {
    ::pclose(input);
    ::sigaction(SIGPIPE, &saved, nullptr);
    throw;
  }
  const int status = ::pclose(input);
  ::sigaction(SIGPIPE, &saved, nullptr);
  check_status(status, program, log, what);
}

// Whether a program wrote `file` to its end (a PNG's IEND chunk, an SVG's </svg>).
bool written_to_end(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff tail_size = std::min<std::streamoff>(size, 64);
  std::string tail(static_cast<std::size_t>(tail_size), '\0');
  in.seekg(size - tail_size);
  in.read(tail.data(), tail_size);
  if (!in) return false;
  if (file.extension() == ".png") return tail.size() >= 8 && tail.compare(tail.size() - 8, 8, "IEND\xae\x42\x60\x82") == 0;
  const auto last = tail.find_last_not_of(" \t\r\n");
  return last != std::string::npos && last >= 5 && tail.compare(last - 5, 6, "</svg>") == 0;
}

// Why another program's write of `file` stopped short, as an errno: the file-size limit it
// reached (EFBIG), a full disk (ENOSPC), or 0 when neither says.
int why_cut_short(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  struct rlimit limit {};
  if (!ec && getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && size >= limit.rlim_cur) return EFBIG;
  struct statvfs disk {};
  if (statvfs(file.parent_path().empty() ? "." : file.parent_path().c_str(), &disk) == 0 && disk.f_bavail == 0) return ENOSPC;
  return 0;
}

void expect_written_to_end(const std::filesystem::path& file, const std::string& what) {
  if (!written_to_end(file)) throw write_failure(file.string(), what, why_cut_short(file));
}

}  // namespace blockrun::pictures
