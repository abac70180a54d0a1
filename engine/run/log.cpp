#include "engine/run/log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "engine/error.hpp"

namespace blockrun {

Log::Log(std::string name, std::vector<std::string> labels, long expected_rows,
         std::optional<std::filesystem::path> csv, bool keep_in_memory, std::vector<double> memory)
    : name_(std::move(name)),
      labels_(std::move(labels)),
      values_(labels_.size()),
      csv_(std::move(csv)),
      keep_(keep_in_memory || !csv_),
      memory_(std::move(memory)),
      expected_rows_(std::max<long>(expected_rows, 0)) {
  // Allocated and touched here, before the first step: appending the expected rows only copies.
  if (keep_)
    reserve_memory(std::max<long>(expected_rows, 0));
  else
    memory_ = {};
  if (csv_) {
    std::error_code ec;
    std::filesystem::create_directories(csv_->parent_path(), ec);
    file_ = std::fopen(csv_->c_str(), "w");
    if (!file_) throw Error("cannot write log file " + csv_->string(), Where::in_file(csv_->string()));
    file_buffer_.resize(1 << 16);
    std::setvbuf(file_, file_buffer_.data(), _IOFBF, file_buffer_.size());
    std::string header = "t";
    for (const auto& l : labels_) header += "," + l;
    header += "\n";
    std::fputs(header.c_str(), file_);
  }
}

Log::~Log() { close(); }

void Log::reserve_memory(long rows) {
  const std::size_t columns = labels_.size() + 1;
  const double bytes = static_cast<double>(rows) * static_cast<double>(columns) * sizeof(double);
  try {
    if (bytes > static_cast<double>(memory_.max_size()) * sizeof(double)) throw std::bad_alloc();
    memory_.resize(static_cast<std::size_t>(rows) * columns);
  } catch (const std::bad_alloc&) {
    memory_ = {};
    throw memory_refusal("the log '" + name_ + "'", rows, columns, bytes, "of memory");
  } catch (const std::length_error&) {
    memory_ = {};
    throw memory_refusal("the log '" + name_ + "'", rows, columns, bytes, "of memory");
  }
}

Error memory_refusal(const std::string& what, long rows, std::size_t columns, double bytes, const std::string& how) {
  return Error(what + " needs " + std::to_string(rows) + " rows x " + std::to_string(columns) + " columns, " +
                   bytes_text(bytes) + " " + how + ", more than there is",
               {}, "write it as CSV, streamed to its file with no memory per row: --format csv, or the sink's "
                   "\"format\": \"csv\"; or keep every d-th row with the sink's decimation");
}

void Log::note_non_finite(double t, const double* values) {
  std::size_t column = 0;
  while (column < values_ && std::isfinite(values[column])) ++column;
  non_finite_ = NonFinite{t, column};
}

void Log::grow_memory(std::size_t at_least) { memory_.resize(std::max(2 * memory_.size(), at_least)); }

void Log::write_row(double t, const double* values) {
  const std::size_t n = labels_.size();
  char line[32 * 64];
  char* p = line;
  char* const end = line + sizeof line - 1;
  p = std::to_chars(p, end, t, std::chars_format::general, 17).ptr;
  for (std::size_t i = 0; i < n; ++i) {
    if (end - p < 32) {  // a very wide row: write what is there and go on
      std::fwrite(line, 1, p - line, file_);
      p = line;
    }
    *p++ = ',';
    p = std::to_chars(p, end, values[i], std::chars_format::general, 17).ptr;
  }
  *p++ = '\n';
  std::fwrite(line, 1, p - line, file_);
}

void Log::flush() {
  if (file_) std::fflush(file_);
}

void Log::close() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

Eigen::MatrixXd Log::matrix() const {
  const long cols = static_cast<long>(labels_.size()) + 1;
  if (keep_) {
    Eigen::MatrixXd m(rows_, cols);
    for (long r = 0; r < rows_; ++r)
      for (long c = 0; c < cols; ++c) m(r, c) = memory_[r * cols + c];
    return m;
  }
  if (file_) std::fflush(file_);
  return read_csv_log(*csv_);
}

std::vector<double> Log::release_memory() {
  rows_ = 0;
  keep_ = false;
  return std::move(memory_);
}

Log& LogBook::open(std::string name, std::vector<std::string> labels, long expected_rows,
                   const std::optional<std::filesystem::path>& out_dir, bool keep_in_memory) {
  if (find(name)) throw Error("two sinks log under the same name '" + name + "'");
  std::optional<std::filesystem::path> csv;
  if (out_dir) csv = *out_dir / (name + ".csv");
  std::vector<double> memory;
  if (next_spare_ < spare_.size()) memory = std::move(spare_[next_spare_++]);
  return logs_.emplace_back(std::move(name), std::move(labels), expected_rows, csv, keep_in_memory, std::move(memory));
}

const Log* LogBook::find(const std::string& name) const {
  for (const auto& log : logs_)
    if (log.name() == name) return &log;
  return nullptr;
}

const Log& LogBook::get(const std::string& name) const {
  if (const Log* log = find(name)) return *log;
  throw Error("no log named '" + name + "'", {}, did_you_mean(name, names()));
}

std::vector<std::string> LogBook::names() const {
  std::vector<std::string> out;
  for (const auto& log : logs_) out.push_back(log.name());
  return out;
}

void LogBook::clear() {
  std::vector<std::vector<double>> spare;
  for (auto& log : logs_) spare.push_back(log.release_memory());
  logs_.clear();
  spare_ = std::move(spare);
  next_spare_ = 0;
}

void LogBook::close_all() {
  for (auto& log : logs_) log.close();
}

Eigen::MatrixXd read_csv_log(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read log file", Where::in_file(file.string()));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    while (p < end) {
      double v = 0;
      auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) throw Error("not a number in log", Where::in_file(file.string(), static_cast<int>(rows.size()) + 2));
      row.push_back(v);
      p = next;
      if (p < end && *p == ',') ++p;
    }
    rows.push_back(std::move(row));
  }
  const long cols = rows.empty() ? 0 : static_cast<long>(rows[0].size());
  Eigen::MatrixXd m(static_cast<long>(rows.size()), cols);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (long c = 0; c < cols; ++c) m(r, c) = rows[r][c];
  return m;
}

}  // namespace blockrun
