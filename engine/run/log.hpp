// Logs of sinks: streamed to CSV as the run goes (docs/diagram-format.md#44-sinks: header t,<labels>, one row per
// record, 17 significant digits), and kept in memory when asked, so the library API can hand a
// log over as an Eigen matrix. Appending never allocates: buffers are sized before the run.
#pragma once

#include <Eigen/Core>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blockrun {

// The text of the last time a log wrote, for the other logs of the run: they record at the same
// times, and a number's text is most of a row's cost.
struct LastTimeText {
  std::uint64_t bits = 0;
  int size = 0;  // 0: none yet
  char text[32] = {};
};

class Log {
 public:
  // `labels` name the columns after t. `expected_rows` sizes the in-memory buffer.
  // `memory` is storage to reuse for the in-memory rows (a previous run's, see LogBook::clear).
  // `last_time` is shared by the logs of a run (LogBook::open); a log alone has its own.
  Log(std::string name, std::vector<std::string> labels, long expected_rows,
      std::optional<std::filesystem::path> csv, bool keep_in_memory, std::vector<double> memory = {},
      std::shared_ptr<LastTimeText> last_time = nullptr);
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;

  // One row: t, then `values` (count = labels().size()). Inline: sinks call it every step.
  void append(double t, const double* values) {
    if (keep_) keep_row(t, values);
    if (file_) write_row(t, values);
    ++rows_;
  }
  // The place of the next row of a log kept in memory only, while the memory set aside before the
  // run has room for it, counted as appended: the caller writes t and the values there (a bounds
  // test, the row's place, the count; no call). Null for a log on file, or for more rows than
  // expected: append() then.
  double* claim_row() {
    if (claim_next_ >= claim_end_) [[unlikely]]
      return nullptr;
    double* const row = claim_next_;  // a running pointer: no row index times the width
    claim_next_ += row_width_;
    ++rows_;
    return row;
  }
  // Both throw a write_failure (a full disk, a file-size limit) the first time the file cannot be
  // written; close() then cuts a torn last row off, so that the file holds complete rows only.
  void flush();
  void close();

  const std::string& name() const { return name_; }
  const std::vector<std::string>& labels() const { return labels_; }
  long rows() const { return rows_; }
  // The rows on file once it is closed: rows(), or after a failed write the complete rows that
  // reached the disk (docs/diagram-format.md#6-running-blockrun).
  long rows_written() const { return write_failed_ ? rows_on_disk_ : rows_; }
  bool write_failed() const { return write_failed_; }
  long expected_rows() const { return expected_rows_; }  // as opened: the rows the run will record
  const std::optional<std::filesystem::path>& file() const { return csv_; }
  // The log as rows of [t, values...]: from memory, or read back from the CSV file.
  Eigen::MatrixXd matrix() const;
  // The in-memory rows [t, values...] where they are, without a copy (row-major; 0 rows when
  // the log is not kept in memory).
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<const RowMajor> rows_in_memory() const {
    return {memory_.data(), keep_ ? rows_ : 0, static_cast<Eigen::Index>(values_ + 1)};
  }
  bool kept_in_memory() const { return keep_; }
  // Where the values first stopped being finite (inf or NaN): the row's time and the column
  // (0-based, into labels()); empty while every value logged is finite. Nothing is added to a
  // step for it: a log in memory is scanned when asked (a run asks once, after its last step), a
  // log on file only notes it as it writes the row's text.
  struct NonFinite {
    double t;
    std::size_t column;
  };
  std::optional<NonFinite> first_non_finite() const;
  // Gives up the in-memory storage (for the next run's log); the log keeps its CSV file.
  std::vector<double> release_memory();

 private:
  void keep_row(double t, const double* __restrict values) {
    const std::size_t at = static_cast<std::size_t>(rows_) * (values_ + 1);
    if (at + values_ + 1 > memory_.size()) [[unlikely]]
      grow_memory(at + values_ + 1);  // more rows than expected
    double* __restrict row = memory_.data() + at;
    row[0] = t;
    std::size_t i = 0;  // in pairs: a loop GCC would make a memmove call of, for a few values
    for (; i + 2 <= values_; i += 2) std::memcpy(row + 1 + i, values + i, 2 * sizeof(double));
    if (i < values_) row[1 + i] = values[i];
    if (claim_end_) claim_next_ = row + row_width_;  // claim_row goes on after this row
  }
  // The first non-finite value of a row, as a NonFinite, or nothing.
  std::optional<NonFinite> non_finite_in(double t, const double* values) const;
  void grow_memory(std::size_t at_least);
  void reserve_memory(long rows);  // the expected rows, or an Error saying how much that is
  void set_claimable_rows();  // after memory_ or the file changes: the rows claim_row() can place
  void write_row(double t, const double* values);  // one CSV line, into text_
  char* write_time(char* p, double t);              // t's text, or the last log's for the same t
  void write_text();                                // text_ to the file
  void write(const char* text, std::size_t size) {
    if (std::fwrite(text, 1, size, file_) != size) [[unlikely]]
      fail_to_write(errno);
  }
  [[noreturn, gnu::cold, gnu::noinline]] void fail_to_write(int error_number);
  void close_file() noexcept;       // closes it, noting a failure
  void keep_complete_rows() noexcept;  // after a failed write: the file cut after its last full row

  std::string name_;
  std::vector<std::string> labels_;
  std::size_t values_ = 0;  // labels_.size(): values per row after t
  std::optional<std::filesystem::path> csv_;
  std::FILE* file_ = nullptr;
  // The rows' text not yet handed to the file, written in pieces of some 64 KiB (room for a row
  // is made before the run).
  std::vector<char> text_;
  std::size_t text_size_ = 0;
  std::size_t row_room_ = 0;  // the most a row's text takes
  std::shared_ptr<LastTimeText> last_time_;
  bool keep_ = false;
  std::vector<double> memory_;  // row-major, rows_ of them used, sized for the expected rows
  long rows_ = 0;
  std::size_t row_width_ = 1;  // values_ + 1
  // For a log in memory only, the place of row rows_ and the end of the whole rows memory_ holds
  // (claim_row's); both null otherwise. Set by set_claimable_rows, moved by every row kept.
  double* claim_next_ = nullptr;
  double* claim_end_ = nullptr;
  long expected_rows_ = 0;
  std::optional<NonFinite> non_finite_;  // a log on file only: noted by write_row
  bool write_failed_ = false;
  int write_errno_ = 0;
  long rows_on_disk_ = 0;
};

// Every log of a run, by name (the sink's path joined by dots).
class LogBook {
 public:
  Log& open(std::string name, std::vector<std::string> labels, long expected_rows,
            const std::optional<std::filesystem::path>& out_dir, bool keep_in_memory);
  // The log of that name, or an Error with the nearest name.
  const Log& get(const std::string& name) const;
  const Log* find(const std::string& name) const;
  std::vector<std::string> names() const;
  void close_all();
  // Closes and forgets every log, keeping their memory for the logs the next run opens: a
  // program run again does not allocate (and fault in) its log buffers afresh.
  void clear();

 private:
  std::deque<Log> logs_;
  std::shared_ptr<LastTimeText> last_time_ = std::make_shared<LastTimeText>();
  std::vector<std::vector<double>> spare_;  // the memory of the last run's logs, in opening order
  std::size_t next_spare_ = 0;
};

// The refusal of a log larger than memory: "<what> needs R rows x C columns, B bytes <how>, more
// than there is", with what to do instead (CSV, decimation).
class Error;
Error memory_refusal(const std::string& what, long rows, std::size_t columns, double bytes, const std::string& how);

// Reads a CSV log written by Log (a header, then rows of numbers, nan and inf among them) back into
// a matrix; refuses (Error) a row that is not one number per column of the header.
Eigen::MatrixXd read_csv_log(const std::filesystem::path& file);

}  // namespace blockrun
