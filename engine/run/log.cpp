#include "engine/run/log.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>

#include "engine/error.hpp"
#include "engine/io/csv.hpp"
#include "engine/signal.hpp"

namespace blockrun {

Log::Log(std::string name, std::vector<std::string> labels, long expected_rows,
         std::optional<std::filesystem::path> csv, bool keep_in_memory, std::vector<double> memory,
         std::shared_ptr<LastTimeText> last_time)
    : name_(std::move(name)),
      labels_(std::move(labels)),
      values_(labels_.size()),
      csv_(std::move(csv)),
      keep_(keep_in_memory || !csv_),
      memory_(std::move(memory)),
      row_width_(values_ + 1),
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
    if (!file_) throw write_failure(csv_->string(), "the log", errno);
    row_room_ = (values_ + 1) * (kCsvNumberRoom + 1);
    text_.resize(std::max<std::size_t>(std::size_t{1} << 16, 2 * row_room_));
    last_time_ = last_time ? std::move(last_time) : std::make_shared<LastTimeText>();
    std::vector<std::string> header = {"t"};
    header.insert(header.end(), labels_.begin(), labels_.end());
    const std::string line = csv_line(header);
    try {
      write(line.data(), line.size());
    } catch (const Error&) {
      std::fclose(file_);  // no Log to close it: the constructor did not finish
      file_ = nullptr;
      throw;
    }
  }
  set_claimable_rows();
}

void Log::set_claimable_rows() {
  if (keep_ && !file_) {
    claim_next_ = memory_.data() + static_cast<std::size_t>(rows_) * row_width_;
    claim_end_ = memory_.data() + memory_.size() / row_width_ * row_width_;
  } else {
    claim_next_ = claim_end_ = nullptr;
  }
}

Log::~Log() { close_file(); }

void Log::fail_to_write(int error_number) {
  write_failed_ = true;
  write_errno_ = error_number;
  throw write_failure(csv_->string(), "the log", error_number);
}

void Log::close_file() noexcept {
  if (!file_) return;
  if (!write_failed_ && text_size_ > 0 && std::fwrite(text_.data(), 1, text_size_, file_) != text_size_) {
    write_failed_ = true;
    write_errno_ = errno;
  }
  text_size_ = 0;
  const int closed = std::fclose(file_);  // writes what is buffered: a full disk shows here
  const int error_number = errno;
  file_ = nullptr;
  if (closed != 0 && !write_failed_) {
    write_failed_ = true;
    write_errno_ = error_number;
  }
  if (write_failed_) keep_complete_rows();
}

void Log::keep_complete_rows() noexcept {
  std::FILE* in = std::fopen(csv_->c_str(), "rb");
  if (!in) {
    rows_on_disk_ = 0;
    return;
  }
  char buffer[1 << 16];
  long lines = 0, offset = 0, after_last_line = 0;
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, in)) > 0; offset += static_cast<long>(got))
    for (std::size_t i = 0; i < got; ++i)
      if (buffer[i] == '\n') {
        ++lines;
        after_last_line = offset + static_cast<long>(i) + 1;
      }
  std::fclose(in);
  std::error_code ec;  // shrinking a file needs no space
  if (after_last_line < offset) std::filesystem::resize_file(*csv_, static_cast<std::uintmax_t>(after_last_line), ec);
  rows_on_disk_ = std::max(0L, lines - 1);  // after the header
}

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

std::optional<Log::NonFinite> Log::non_finite_in(double t, const double* values) const {
  for (std::size_t column = 0; column < values_; ++column)
    if (!std::isfinite(values[column])) return NonFinite{t, column};
  return std::nullopt;
}

std::optional<Log::NonFinite> Log::first_non_finite() const {
  if (!keep_) return non_finite_;
  const std::size_t width = values_ + 1, used = static_cast<std::size_t>(rows_) * width;
  if (used > memory_.size()) return std::nullopt;  // released
  // In chunks, each tested with no branch per value (any_non_finite); the exact row is looked for
  // only in a chunk that has one.
  constexpr std::size_t kChunk = 1024;
  for (std::size_t from = 0; from < used; from += kChunk) {
    const std::size_t to = std::min(used, from + kChunk);
    if (!any_non_finite(memory_.data() + from, to - from)) [[likely]]
      continue;
    for (std::size_t r = from / width; r * width < to; ++r)
      if (auto bad = non_finite_in(memory_[r * width], memory_.data() + r * width + 1)) return bad;
  }
  return std::nullopt;
}

void Log::grow_memory(std::size_t at_least) {
  memory_.resize(std::max(2 * memory_.size(), at_least));
  set_claimable_rows();
}

void Log::write_row(double t, const double* values) {
  if (!keep_ && !non_finite_ && any_non_finite(values, values_)) [[unlikely]]
    non_finite_ = non_finite_in(t, values);
  if (text_size_ + row_room_ > text_.size()) [[unlikely]]
    write_text();
  char* p = text_.data() + text_size_;
  p = write_time(p, t);
  for (std::size_t i = 0; i < values_; ++i) {
    *p++ = ',';
    p = write_csv_number(p, values[i]);
  }
  *p++ = '\n';
  text_size_ = static_cast<std::size_t>(p - text_.data());
}

char* Log::write_time(char* p, double t) {
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  LastTimeText& last = *last_time_;
  static_assert(sizeof last.text >= kCsvNumberChars && kCsvNumberRoom >= sizeof last.text);
  if (last.size != 0 && last.bits == bits) {
    std::memcpy(p, last.text, sizeof last.text);
    return p + last.size;
  }
  char* const end = write_csv_number(p, t);
  std::memcpy(last.text, p, sizeof last.text);
  last.bits = bits;
  last.size = static_cast<int>(end - p);
  return end;
}

void Log::write_text() {
  const std::size_t size = text_size_;
  text_size_ = 0;  // written or failed: never again
  write(text_.data(), size);
}

void Log::flush() {
  if (!file_ || write_failed_) return;
  write_text();
  if (std::fflush(file_) != 0) fail_to_write(errno);
}

void Log::close() {
  const bool failed_before = write_failed_;
  close_file();
  if (write_failed_ && !failed_before) throw write_failure(csv_->string(), "the log", write_errno_);
}

Eigen::MatrixXd Log::matrix() const {
  const long cols = static_cast<long>(labels_.size()) + 1;
  if (keep_) {
    Eigen::MatrixXd m(rows_, cols);
    for (long r = 0; r < rows_; ++r)
      for (long c = 0; c < cols; ++c) m(r, c) = memory_[r * cols + c];
    return m;
  }
  if (file_) const_cast<Log&>(*this).flush();  // the rows so far, on file (a Log is never const itself)
  return read_csv_log(*csv_);
}

std::vector<double> Log::release_memory() {
  rows_ = 0;
  keep_ = false;
  claim_next_ = claim_end_ = nullptr;
  return std::move(memory_);
}

Log& LogBook::open(std::string name, std::vector<std::string> labels, long expected_rows,
                   const std::optional<std::filesystem::path>& out_dir, bool keep_in_memory) {
  if (find(name)) throw Error("two sinks log under the same name '" + name + "'");
  std::optional<std::filesystem::path> csv;
  if (out_dir) csv = *out_dir / (name + ".csv");
  std::vector<double> memory;
  if (next_spare_ < spare_.size()) memory = std::move(spare_[next_spare_++]);
  if (!last_time_) last_time_ = std::make_shared<LastTimeText>();  // moved from
  return logs_.emplace_back(std::move(name), std::move(labels), expected_rows, csv, keep_in_memory, std::move(memory),
                            last_time_);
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
  std::optional<Error> first;
  for (auto& log : logs_) {
    try {
      log.close();
    } catch (const Error& e) {
      if (!first) first = e;
    }
  }
  if (first) throw *first;
}

Eigen::MatrixXd read_csv_log(const std::filesystem::path& file) {
  std::optional<CsvReader> opened = CsvReader::open(file, Where::in_file(file.string()));
  if (!opened) throw Error("cannot read log file", Where::in_file(file.string()));
  CsvReader& reader = *opened;
  CsvRecord record;
  if (!reader.next(record)) return {};  // header
  const std::size_t cols = record.fields.size();
  std::vector<double> values;  // row by row
  long rows = 0;
  while (reader.next(record)) {
    if (record.fields.size() != cols)
      throw Error("a row of " + std::to_string(record.fields.size()) + " in a log of " + std::to_string(cols) + " columns",
                  reader.where(record.line), "a log has one value per column of its header in every row: was it cut short?");
    for (const CsvField& f : record.fields) {
      double v = 0;
      const CsvNumber n = parse_csv_number(f.text, v);
      if (n != CsvNumber::Ok && n != CsvNumber::NotFinite) throw Error("not a number in log", reader.where(f.line));
      values.push_back(v);
    }
    ++rows;
  }
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, static_cast<long>(cols));
}

}  // namespace blockrun
