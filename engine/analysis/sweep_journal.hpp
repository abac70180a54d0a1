// Nothing finished is lost (docs/sweeps.md#nothing-finished-is-lost): DIR/journal.csv gets each
// case's results.csv row the moment the case ends, so a sweep killed in any way, SIGKILL included,
// loses only the cases running then, and `blockrun sweep ... --resume` runs the others.
//
// The journal is a CSV file: the header of results.csv with `seconds,worker,check` after it, then
// one line per finished case, in the order they finished: the case's results.csv row, how long it
// took and who ran it (timings.csv's fields), and `check`, 16 hex digits of the 64-bit FNV-1a hash
// of every byte of the line before its last comma. A line break or a backslash inside a value is
// written `\n`, `\r` or `\\`, so that each case is one line. A line that does not end in a line
// break, or whose check does not match, is a row torn by a kill mid-write and is never read as a
// row: its case runs again.
//
// DIR/shard.json records, next to the shard, a hash of every file the results depend on (the
// sweep file, the diagram and its subsystem files, the data and robot files its blocks name), so
// that --resume refuses a folder whose sweep changed since.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/sweep.hpp"

namespace blockrun {

class SweepJournal {
 public:
  // A fresh journal, dir/journal.csv made anew (what it held is dropped) with its header.
  static SweepJournal start(const Sweep& sweep, const std::filesystem::path& dir);
  // An interrupted sweep's journal: its finished cases read back (a torn last line is cut off,
  // a line whose check fails is skipped), then open for the cases still to run. Refuses (Error)
  // a journal that is missing or whose header is not this sweep's.
  static SweepJournal resume(const Sweep& sweep, const std::filesystem::path& dir);

  SweepJournal(SweepJournal&& other) noexcept;
  SweepJournal& operator=(SweepJournal&&) = delete;
  SweepJournal(const SweepJournal&) = delete;
  ~SweepJournal();

  const std::filesystem::path& file() const { return file_; }
  // The cases resume() read back, in case order.
  const std::vector<CaseResult>& finished() const { return finished_; }
  // Lines resume() could not take as rows (torn or altered), the torn last one included.
  long skipped_lines() const { return skipped_; }

  // Appends r's line to the file, which is mapped into memory (MAP_SHARED): the line is in the
  // system's page cache, what any reader of the file sees, once the copy is done, without a system
  // call, and a process killed after it (SIGKILL included) keeps it. Not fsync'd: a machine that
  // loses power may lose the last rows, which --resume then runs again. The file grows by
  // fallocated steps of 1 MiB or more (so a full disk is an Error here, not a SIGBUS later), which
  // leaves zero bytes after the last line until the journal is closed, or after a kill; resume()
  // cuts them off. Throws Error (exit 1) naming the file when it cannot grow. Not thread-safe:
  // SweepQueue calls it under its lock.
  // Keeps the row it makes in r.row, for results.csv.
  void append(CaseResult& r);

 private:
  SweepJournal(const Sweep& sweep, std::filesystem::path file);
  // Opens the file, `length` bytes of it kept (0: made empty), for appending after them.
  void open(std::size_t length);
  void append_bytes(std::string_view bytes);
  void reserve(std::size_t bytes);
  [[noreturn]] void fail(const std::string& doing) const;

  const Sweep* sweep_;
  std::filesystem::path file_;
  int fd_ = -1;
  char* map_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;  // the lines' bytes; the file's (and the mapping's)
  std::vector<CaseResult> finished_;
  long skipped_ = 0;
  std::string line_;  // reused from row to row
};

// The journal's line for r (with its '\n'), and r read back from one (false when the line is
// torn, altered, or not a row of this sweep).
std::string journal_line(const Sweep& sweep, const CaseResult& r);
bool read_journal_line(const Sweep& sweep, std::string_view line, CaseResult& r);

// The files a sweep's results depend on, each with the hash of its bytes ("fnv1a64:<16 hex>"),
// by absolute path: the sweep file, the diagram and its subsystem files, and every existing file
// a block parameter or a definition (a robot's URDF) names.
std::vector<std::pair<std::string, std::string>> sweep_sources(const Sweep& sweep);

// Refuses (Error, exit 2) to resume into dir unless dir/shard.json was written by this sweep's
// shard `shard` of `shards` and no file of sweep_sources() changed since; the message names
// what changed.
void check_resume(const Sweep& sweep, const std::filesystem::path& dir, long shard, long shards);

}  // namespace blockrun
