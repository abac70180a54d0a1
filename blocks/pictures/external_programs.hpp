// The programs blockrun runs for its pictures: Debian's gnuplot (plots), Graphviz's dot (diagram
// drawings) and ffmpeg (mp4). A run without pictures needs none of them; one that needs a missing
// program is refused before its first step with the program's name and the package to install.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace blockrun::pictures {

// The absolute path of `program` found on PATH, or an Error: "gnuplot is not installed (needed
// for <why>): install it with `apt-get install <package>`".
std::filesystem::path require_program(const std::string& program, const std::string& package, const std::string& why);

// A fresh folder under the system's temporary folder, removed with everything in it when the
// object goes (kept if keep() was called or BLOCKRUN_KEEP_TEMP is set, to look at the scripts).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

// Runs `program` (a path from require_program) with `args`, in `dir`; its output goes to
// dir/<name of program>.log. A non-zero exit status throws an Error quoting the last lines.
void run_program(const std::filesystem::path& program, const std::vector<std::string>& args,
                 const std::filesystem::path& dir, const std::string& what);

// The same, with `write` feeding the program's standard input.
void pipe_to_program(const std::filesystem::path& program, const std::vector<std::string>& args,
                     const std::filesystem::path& dir, const std::string& what,
                     const std::function<void(std::FILE* input)>& write);

// gnuplot and dot go on, and exit 0, when their writes fail: a picture they wrote is checked to
// its end (a PNG's IEND chunk, an SVG's </svg>), else a run failure names the file and the
// reason (a file-size limit, a full disk), as write_failure says it.
void expect_written_to_end(const std::filesystem::path& file, const std::string& what);
bool written_to_end(const std::filesystem::path& file);
// Why a program's write of `file` stopped short, as an errno: the file-size limit it reached
// (EFBIG), a full disk (ENOSPC), or 0 when neither says.
int why_cut_short(const std::filesystem::path& file);

}  // namespace blockrun::pictures
