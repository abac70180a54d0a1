// Logs of sinks: streamed to CSV as the run goes (spec 4.4: header t,<labels>, one row per
// record, 17 significant digits), and kept in memory when asked, so the library API can hand a
// log over as an Eigen matrix. Appending never allocates: buffers are sized before the run.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace blockrun {

class Log {
 public:
  // `labels` name the columns after t. `expected_rows` sizes the in-memory buffer.
  Log(std::string name, std::vector<std::string> labels, long expected_rows,
      std::optional<std::filesystem::path> csv, bool keep_in_memory);
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;

  // One row: t, then `values` (count = labels().size()).
  void append(double t, const double* values);
  void flush();
  void close();

  const std::string& name() const { return name_; }
  const std::vector<std::string>& labels() const { return labels_; }
  long rows() const { return rows_; }
  const std::optional<std::filesystem::path>& file() const { return csv_; }
  // The log as rows of [t, values...]: from memory, or read back from the CSV file.
  Eigen::MatrixXd matrix() const;

 private:
  std::string name_;
  std::vector<std::string> labels_;
  std::optional<std::filesystem::path> csv_;
  std::FILE* file_ = nullptr;
  std::vector<char> file_buffer_;
  bool keep_ = false;
  std::vector<double> memory_;  // row-major, reserved for the expected rows
  long rows_ = 0;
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

 private:
  std::deque<Log> logs_;
};

// Reads a CSV log written by Log (header, then numbers) back into a matrix.
Eigen::MatrixXd read_csv_log(const std::filesystem::path& file);

}  // namespace blockrun
