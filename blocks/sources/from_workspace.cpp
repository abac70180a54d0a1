#include "blocks/sources/from_workspace.hpp"

#include "blocks/common/elementwise.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include "engine/error.hpp"
#include "engine/io/csv.hpp"
#include "engine/io/file_cache.hpp"
#include "engine/io/matfile.hpp"

namespace blockrun::blocks {

namespace {

// The header for a message: its first 12 names, then how many more.
std::string header_text(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 12;
  if (names.size() <= kShown) return join(names, ",");
  const std::vector<std::string> first(names.begin(), names.begin() + kShown);
  return join(first, ",") + ",... (" + std::to_string(names.size() - kShown) + " more)";
}

// How a sample time stands to the ones before it (docs/diagram-format.md#41-sources): later;
// equal to the previous one, a jump (the first of the two is the value just before it, the
// second the value from then on, as in Simulink's From Workspace); equal to the two before it, a
// third sample at one time, which means nothing; or earlier (NaN counts as earlier).
enum class TimeStep { Later, Jump, Third, Earlier };
TimeStep time_step(double t, double previous, const double* before_previous) {
  if (t > previous) return TimeStep::Later;
  if (t == previous) return before_previous && *before_previous == previous ? TimeStep::Third : TimeStep::Jump;
  return TimeStep::Earlier;
}

const char* const kTimesHint =
    "times must be increasing; two samples at one time make a jump, the first the value just before it and "
    "the second the value from then on, but a third at that time is one too many";

bool is_mat_file(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mat";
}

// `columns` as written: names (a CSV file's) or 1-based numbers (a MAT-file's).
struct ColumnChoice {
  std::vector<std::string> names;
  std::vector<long> numbers;
};

ColumnChoice column_choice(const Params& params) {
  const Json& j = params.json("columns");
  const Json items = j.is_array() ? j : Json::array({j});
  ColumnChoice c;
  for (const Json& e : items) {
    if (e.is_string()) {
      c.names.push_back(e.get<std::string>());
    } else if (e.is_number() && std::isfinite(e.get<double>()) && e.get<double>() == std::floor(e.get<double>())) {
      c.numbers.push_back(static_cast<long>(e.get<double>()));
    } else {
      throw params.error("columns", "expected column names or 1-based column numbers, found " + e.dump(),
                         "a CSV file's columns by name ([\"x\", \"y\"]), a MAT-file's by number ([1, 2])");
    }
  }
  if (!c.names.empty() && !c.numbers.empty())
    throw params.error("columns", "mixes names and numbers",
                       "a CSV file's columns by name ([\"x\", \"y\"]), a MAT-file's by number ([1, 2])");
  if (c.names.empty() && c.numbers.empty())
    throw params.error("columns", "is empty", "name at least one column, or leave 'columns' out for all");
  return c;
}

}  // namespace

BlockInfo FromWorkspace::info() {
  return BlockInfo("FromWorkspace", "sources",
                   "Plays back sampled data: from a CSV `file` (a header row of names, the first column time, "
                   "increasing), from a MATLAB MAT-file (a `file` ending in .mat, levels 5, 7 and 7.3: "
                   "the `variable`, either a real double matrix [t, u] whose first column is time or Simulink's "
                   "structure with time, fields time (N x 1) and signals.values (N x n)) or from inline `time` + "
                   "`data` (one row of data per time). Outputs the selected `columns` as a column vector, "
                   "interpolated linearly (v_i + (t - t_i)/(t_{i+1} - t_i)*(v_{i+1} - v_i)) or held (zoh: the "
                   "last sample at or before t). Before the first sample: the first value. After the last: hold "
                   "it, extrapolate the last segment (linear only; zoh holds) or zero. Two samples at one time are "
                   "a jump, as in Simulink: the first is the value just before that time, the second the value "
                   "at it and after (data ending in a jump holds after it); three at one time are refused. Bad "
                   "data is refused with "
                   "the file, line and column (the CSV column, 1-based), or for a MAT-file the file, the "
                   "variable and the row. A MAT-file is read whole when the diagram is compiled: 8 bytes per "
                   "value, as for a CSV file. With zoh under zero crossing (ode45, cvode) each sample time is a time "
                   "event: the solver stops exactly there and the output holds between events "
                   "(docs/diagram-format.md#events).")
      .param(ParamSpec::string("file", nullptr,
                               "a CSV file or a MAT-file (*.mat), relative to the diagram's folder (or give time + "
                               "data instead)")
                 .may_be_absent())
      .param(ParamSpec::string("variable", nullptr,
                               "the MAT-file's variable to play back (default: the file's only variable)")
                 .may_be_absent())
      .param(ParamSpec::vector("time", nullptr, "inline sample times, increasing, two at one time a jump (with data)").may_be_absent())
      .param(ParamSpec::matrix("data", nullptr,
                               "inline samples, one row per time (a vector: one value per time)")
                 .may_be_absent())
      .param(ParamSpec::json("columns", nullptr,
                             "the columns to output, in order: a CSV file's by name ([\"x\", \"y\"]), a MAT-file's "
                             "by 1-based number among the data columns ([1, 3]; time is not one); default: every "
                             "column but time")
                 .may_be_absent())
      .param(ParamSpec::choice("interpolation", {"linear", "zoh"}, "linear",
                               "linear: between samples; zoh: the last sample at or before t"))
      .param(ParamSpec::choice("after_final", {"hold", "extrapolate", "zero"}, "hold",
                               "after the last sample: hold it, extrapolate the last segment (linear only; "
                               "zoh holds), or output zero"))
      .output("out", "the selected columns at t, m x 1");
}

FromWorkspace::FromWorkspace(const Params& params) : Block(params) {
  zoh_ = params.string("interpolation") == "zoh";
  const std::string& after = params.string("after_final");
  after_final_ = after == "zero" ? AfterFinal::Zero : after == "extrapolate" ? AfterFinal::Extrapolate : AfterFinal::Hold;

  const bool file = params.given("file");
  const bool time = params.given("time");
  const bool data = params.given("data");
  if (file && (time || data))
    throw params.error(time ? "time" : "data", "is given together with 'file'",
                       "give the samples either in a CSV file or inline as time + data, not both");
  if (!file && !time && !data)
    throw params.block_error("has no data", "give 'file' (a CSV file) or 'time' and 'data'");
  if (params.given("variable") && !(file && is_mat_file(params.string("file"))))
    throw params.error("variable", "only names a variable of a MAT-file",
                       file ? "the file '" + params.string("file") + "' is read as CSV; a MAT-file's name ends in .mat"
                            : "give a MAT-file as 'file', or leave 'variable' out");
  if (file) {
    // Read and checked once while the file is unchanged: a sweep compiles the diagram once per case.
    struct Samples {
      std::vector<double> times;
      Eigen::MatrixXd values;
    };
    const std::string variant = (params.given("variable") ? params.string("variable") : std::string()) + '\n' +
                                (params.given("columns") ? params.json("columns").dump() : std::string());
    const auto samples = read_cached<Samples>(params.resolve_path(params.string("file")), variant, [&] {
      if (is_mat_file(params.string("file"))) read_mat(params);
      else read_csv(params);
      return Samples{times_, values_};
    });
    times_ = samples->times;
    values_ = samples->values;
  } else {
    if (!time) throw params.error("data", "is given without 'time'", "inline data needs a 'time' vector, one per row");
    if (!data) throw params.error("time", "is given without 'data'", "inline samples need 'data', one row per time");
    if (params.given("columns"))
      throw params.error("columns", "only selects columns of a file (CSV or MAT)",
                         "with inline data, write only the columns you want in 'data'");
    read_inline(params);
  }
  const std::size_t n = times_.size();
  starts_with_jump_ = n > 1 && times_[0] == times_[1];
  ends_with_jump_ = n > 1 && times_[n - 2] == times_[n - 1];  // no last segment to extrapolate: it holds
  add_output("out");
  if (zoh_) {
    declare_piecewise_constant();  // the last sample at or before t_k, over the whole interval
    declare_time_events();         // ... or, under zero crossing, each sample time exactly
  }
}

double FromWorkspace::next_time_event(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return it == times_.end() ? std::numeric_limits<double>::infinity() : *it;
}

void FromWorkspace::read_inline(const Params& params) {
  const Eigen::VectorXd time = params.vector("time");
  Eigen::MatrixXd data = params.matrix("data");
  const Eigen::Index n = time.size();
  if (n == 0) throw params.error("time", "is empty", "give at least one sample time");
  // A single sample written as a flat array [a, b, c] is one row, not three.
  if (n == 1 && data.cols() == 1 && data.rows() > 1) data.transposeInPlace();
  if (data.rows() != n)
    throw params.error("data",
                       "has " + std::to_string(data.rows()) + " rows but 'time' has " + std::to_string(n) + " samples",
                       "give one row of data per time");
  if (data.cols() == 0) throw params.error("data", "has no columns");
  for (Eigen::Index i = 1; i < n; ++i) {
    const TimeStep step = time_step(time(i), time(i - 1), i >= 2 ? &time(i - 2) : nullptr);
    if (step == TimeStep::Earlier)
      throw params.error("time",
                         "is not increasing: element " + std::to_string(i + 1) + " (" + number_text(time(i)) +
                             ") follows " + number_text(time(i - 1)),
                         kTimesHint);
    if (step == TimeStep::Third)
      throw params.error("time",
                         "has three samples at " + number_text(time(i)) + " (elements " + std::to_string(i - 1) + ", " +
                             std::to_string(i) + " and " + std::to_string(i + 1) + ")",
                         kTimesHint);
  }
  times_.assign(time.data(), time.data() + n);
  values_ = data.transpose();
}

void FromWorkspace::read_csv(const Params& params) {
  const std::string path = params.resolve_path(params.string("file"));
  Where file_where = Where::in_file(path);
  file_where.block = params.block();
  file_where.type = params.type();
  std::optional<CsvReader> file = CsvReader::open(path, file_where);
  if (!file) throw params.error("file", "cannot open '" + path + "'", "the path is relative to the diagram's folder");
  CsvReader& reader = *file;
  // Columns in messages are the CSV's (1-based), as docs/diagram-format.md#41-sources says.
  auto fail = [&](int line, int column, const std::string& message, const std::string& hint = {}) {
    return Error(message, reader.where(line, column), hint);
  };

  // Header.
  CsvRecord record;
  if (!reader.next(record)) throw fail(1, 1, "the file is empty", "expected a header row of names, then rows of numbers");
  const int header_line = record.line;
  const std::vector<std::string> names = record.texts();
  {
    std::map<std::string, int> seen;
    for (std::size_t j = 0; j < names.size(); ++j) {
      const std::string& name = names[j];
      if (name.empty()) continue;
      if (auto it = seen.find(name); it != seen.end())
        throw fail(header_line, static_cast<int>(j) + 1,
                   "column " + std::to_string(j + 1) + " is named '" + name + "' like column " +
                       std::to_string(it->second),
                   "give every column its own name");
      seen[name] = static_cast<int>(j) + 1;
    }
    // A header of numbers is data without a header.
    double probe = 0;
    const auto is_number = [&](const std::string& f) {
      const CsvNumber n = parse_csv_number(f, probe);
      return n == CsvNumber::Ok || n == CsvNumber::NotFinite;
    };
    if (names.size() > 1 && std::all_of(names.begin(), names.end(), is_number))
      throw fail(header_line, 1, "the first row is numbers, not a header of names",
                 "start the file with a row of column names, such as t,x,y");
  }
  const std::size_t width = names.size();

  // Which columns to output.
  std::vector<std::size_t> selected;
  if (params.given("columns")) {
    const ColumnChoice choice = column_choice(params);
    if (!choice.numbers.empty())
      throw params.error("columns", "chooses a CSV file's columns by number",
                         "a CSV file's columns are chosen by name; its header is: " + join(names, ","));
    const std::vector<std::string>& wanted = choice.names;
    // Names to columns once (the names are distinct): each wanted column costs one lookup, not a
    // pass over the header.
    std::unordered_map<std::string, std::size_t> column_of;
    for (std::size_t j = 0; j < names.size(); ++j)
      if (!names[j].empty()) column_of.emplace(names[j], j);
    for (const std::string& name : wanted) {
      const auto it = column_of.find(name);
      if (it == column_of.end()) {
        std::vector<std::string> candidates;
        for (const std::string& n : names)
          if (!n.empty()) candidates.push_back(n);
        Error e = fail(header_line, 0, "has no column '" + name + "' (its header is: " + header_text(names) + ")",
                       did_you_mean(name, candidates));
        Where w = e.where();
        w.parameter = "columns";
        throw Error(e.message(), w, e.hint());
      }
      selected.push_back(it->second);
    }
  } else {
    if (width < 2)
      throw fail(header_line, 2, "has only a time column", "add a column of data after the time column");
    for (std::size_t j = 1; j < width; ++j) selected.push_back(j);
  }

  // Rows.
  std::vector<double> row(width);
  std::vector<double> flat;  // sample-major: the selected values of each row, in order
  while (reader.next(record)) {
    const std::vector<CsvField>& fields = record.fields;
    const int line_no = record.line;
    if (fields.size() != width) {
      const int column = static_cast<int>(std::min(fields.size(), width)) + 1;
      throw fail(line_no, column,
                 "has " + std::to_string(fields.size()) + " fields but the header has " + std::to_string(width),
                 "every row needs one value per column of the header");
    }
    for (std::size_t j = 0; j < width; ++j) {
      const std::string& f = fields[j].text;
      // (Only for a message: built per field, a long header name would cost its length per row.)
      const auto column_name = [&] { return names[j].empty() ? std::string() : " ('" + names[j] + "')"; };
      switch (parse_csv_number(f, row[j])) {
        case CsvNumber::Ok:
          break;
        case CsvNumber::Empty:
          throw fail(line_no, static_cast<int>(j) + 1, "column " + std::to_string(j + 1) + column_name() + " is empty",
                     "every field must be a number");
        case CsvNumber::NotANumber:
          throw fail(line_no, static_cast<int>(j) + 1,
                     "column " + std::to_string(j + 1) + column_name() + ": '" + f + "' is not a number");
        case CsvNumber::NotFinite:
          throw fail(line_no, static_cast<int>(j) + 1,
                     "column " + std::to_string(j + 1) + column_name() + ": '" + f + "' is not a finite number",
                     "NaN and infinity are not data");
      }
    }
    if (!times_.empty()) {
      const std::size_t n = times_.size();
      const TimeStep step = time_step(row[0], times_.back(), n >= 2 ? &times_[n - 2] : nullptr);
      if (step == TimeStep::Earlier)
        throw fail(line_no, 1,
                   "time " + fields[0].text + " does not come after the previous row's time " + number_text(times_.back()),
                   std::string("the first column is time: ") + kTimesHint);
      if (step == TimeStep::Third)
        throw fail(line_no, 1, "time " + fields[0].text + " is the third row at that time", kTimesHint);
    }
    times_.push_back(row[0]);
    for (std::size_t j : selected) flat.push_back(row[j]);
  }
  if (times_.empty()) throw fail(header_line + 1, 1, "has a header but no data rows", "add rows of numbers after the header");

  values_.resize(static_cast<Eigen::Index>(selected.size()), static_cast<Eigen::Index>(times_.size()));
  for (Eigen::Index i = 0; i < values_.cols(); ++i)
    for (Eigen::Index j = 0; j < values_.rows(); ++j) values_(j, i) = flat[static_cast<std::size_t>(i * values_.rows() + j)];
}

// A MAT-file: the variable (a [t, u] matrix or Simulink's structure with time), checked row by
// row as a CSV file is; messages name the file, the variable and the row (1-based).
void FromWorkspace::read_mat(const Params& params) {
  const std::string path = params.resolve_path(params.string("file"));
  auto where = [&](const std::string& field = {}) {
    Where w;
    w.file = path;
    w.block = params.block();
    w.type = params.type();
    w.field = field;
    return w;
  };
  std::optional<matfile::Reader> reader;
  try {
    reader.emplace(path);
  } catch (const Error& e) {
    Where w = where();
    w.parameter = "file";
    throw Error(e.message(), w, e.hint());
  }
  const std::vector<std::string>& names = reader->variables();
  if (names.empty())
    throw Error("holds no variables", where(), "save the data into it from MATLAB or Octave: save('file.mat', 'name')");
  std::string name;
  if (params.given("variable")) {
    name = params.string("variable");
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw params.error("variable", "'" + path + "' has no variable '" + name + "' (it holds: " + join(names) + ")",
                         did_you_mean(name, names));
  } else if (names.size() == 1) {
    name = names.front();
  } else {
    throw params.error("file", "'" + path + "' holds " + std::to_string(names.size()) + " variables (" + join(names) + ")",
                       "say which with 'variable'");
  }
  const std::string var = "variable '" + name + "'";
  matfile::Value value;
  try {
    value = reader->read(name);
  } catch (const Error& e) {
    throw Error(e.message(), where(), e.hint());
  }
  reader.reset();

  const std::string expected = "a real double matrix [t, u] (time in the first column) or Simulink's structure with "
                               "time (fields time and signals.values)";
  Eigen::VectorXd time;
  Eigen::MatrixXd data;  // one row per sample
  std::string time_name;  // how the messages call it
  bool from_struct = false;
  if (value.kind == matfile::Value::Kind::Matrix) {
    const Eigen::MatrixXd& m = value.matrix;
    if (m.rows() == 0 || m.cols() == 0)
      throw Error(var + " is empty (" + value.what + ")", where(), "expected " + expected);
    if (m.cols() < 2)
      throw Error(var + " is " + value.what + ": only a time column", where(),
                  "a [t, u] matrix has time in its first column and data after it; one row per sample");
    time = m.col(0);
    data = m.rightCols(m.cols() - 1);
    time_name = "time (column 1)";
  } else if (value.kind == matfile::Value::Kind::Struct) {
    const matfile::Value* t = value.field("time");
    const matfile::Value* signals = value.field("signals");
    const matfile::Value* values = signals && signals->kind == matfile::Value::Kind::Struct ? signals->field("values") : nullptr;
    if (!t || !signals)
      throw Error(var + " is a struct without the field" + std::string(!t && !signals ? "s time and signals" : !t ? " time" : " signals") +
                      " (its fields: " + join(value.field_names) + ")",
                  where(), "expected " + expected);
    if (signals->kind != matfile::Value::Kind::Struct)
      throw Error(var + ": signals is " + signals->what + ", not a 1 x 1 struct", where(), "expected " + expected);
    if (!values)
      throw Error(var + ": signals has no field values (its fields: " + join(signals->field_names) + ")", where(),
                  "expected " + expected);
    if (t->kind != matfile::Value::Kind::Matrix)
      throw Error(var + ": time is " + t->what + ", not a real double vector", where(), "expected N x 1 sample times");
    if (t->matrix.size() == 0)
      throw Error(var + ": time is empty (Simulink's structure without time)", where(),
                  "save it as a structure with time, or as a [t, u] matrix");
    if (values->kind != matfile::Value::Kind::Matrix)
      throw Error(var + ": signals.values is " + values->what + ", not a real double matrix", where(),
                  "expected N x n values, one row per sample time");
    const Eigen::MatrixXd& tm = t->matrix;
    const Eigen::MatrixXd& vm = values->matrix;
    const bool column = tm.cols() == 1, row = tm.rows() == 1 && tm.cols() == vm.rows();
    if (!column && !row)
      throw Error(var + ": time is " + t->what + ", not a vector", where(), "expected N x 1 sample times");
    time = column ? Eigen::VectorXd(tm.col(0)) : Eigen::VectorXd(tm.row(0).transpose());
    if (vm.rows() != time.size())
      throw Error(var + ": signals.values has " + std::to_string(vm.rows()) + " rows but time has " +
                      std::to_string(time.size()) + " samples",
                  where(), "give one row of values per sample time");
    if (vm.cols() == 0) throw Error(var + ": signals.values has no columns", where());
    data = vm;
    time_name = "time";
    from_struct = true;
  } else {
    throw Error(var + " is " + value.what + ", not " + expected, where(),
                value.what.find("struct array") != std::string::npos ? "give a 1 x 1 struct" : "");
  }

  // Which data columns (1-based among them).
  std::vector<Eigen::Index> selected;
  if (params.given("columns")) {
    const ColumnChoice choice = column_choice(params);
    if (!choice.names.empty())
      throw params.error("columns", "names columns, but a MAT-file's columns are chosen by number",
                         "[1, 2] for the first two data columns of " + var + " (it has " +
                             std::to_string(data.cols()) + "; time is not one)");
    for (long k : choice.numbers) {
      if (k < 1 || k > data.cols())
        throw params.error("columns", std::to_string(k) + " is not a data column of " + var + ": it has " +
                                          std::to_string(data.cols()) + " (1.." + std::to_string(data.cols()) + ")",
                           "columns are numbered from 1 among the data columns; time is not one");
      selected.push_back(static_cast<Eigen::Index>(k - 1));
    }
  } else {
    for (Eigen::Index j = 0; j < data.cols(); ++j) selected.push_back(j);
  }

  const Eigen::Index n = time.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string at = var + ", row " + std::to_string(i + 1);
    if (!std::isfinite(time(i)))
      throw Error(time_name + " is " + (std::isnan(time(i)) ? std::string("NaN") : number_text(time(i))) + ", not a finite number", where(at), "NaN and infinity are not data");
    const TimeStep step = i == 0 ? TimeStep::Later : time_step(time(i), time(i - 1), i >= 2 ? &time(i - 2) : nullptr);
    if (step == TimeStep::Earlier)
      throw Error(time_name + " " + number_text(time(i)) + " does not come after the previous row's time " +
                      number_text(time(i - 1)),
                  where(at), kTimesHint);
    if (step == TimeStep::Third)
      throw Error(time_name + " " + number_text(time(i)) + " is the third row at that time", where(at), kTimesHint);
    for (Eigen::Index j = 0; j < data.cols(); ++j)
      if (!std::isfinite(data(i, j)))
        throw Error((from_struct ? "signals.values column " + std::to_string(j + 1)
                                 : "column " + std::to_string(j + 2) + " (data column " + std::to_string(j + 1) + ")") +
                        " is " + (std::isnan(data(i, j)) ? std::string("NaN") : number_text(data(i, j))) + ", not a finite number",
                    where(at), "NaN and infinity are not data");
  }
  times_.assign(time.data(), time.data() + n);
  values_.resize(static_cast<Eigen::Index>(selected.size()), n);
  for (std::size_t j = 0; j < selected.size(); ++j) values_.row(static_cast<Eigen::Index>(j)) = data.col(selected[j]).transpose();
}

void FromWorkspace::infer_sizes(SizeContext& sizes) { sizes.set_output(0, {static_cast<int>(values_.rows()), 1}); }

void FromWorkspace::initialize() { cursor_ = 0; }

// Inline (output() calls it every step): a few forward steps of the cursor, as t usually moves by
// less than a sample; the binary search apart.
inline std::size_t FromWorkspace::interval(double t) {
  if (t >= times_[cursor_]) {
    for (int tries = 0; tries < 8; ++tries) {
      if (cursor_ + 1 >= times_.size() || t < times_[cursor_ + 1]) return cursor_;
      ++cursor_;
    }
  }
  return search(t);
}

// Backwards, or far ahead: binary search for the last t_i <= t.
std::size_t FromWorkspace::search(double t) {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  cursor_ = static_cast<std::size_t>(it - times_.begin()) - 1;
  return cursor_;
}

void FromWorkspace::output(const Step& step) {
  auto y = out(0);
  const double t = step.t;
  const std::size_t n = times_.size();
  if (t <= times_.front()) {
    // At the time of a jump the second sample holds (docs/diagram-format.md#41-sources).
    y = values_.col(t == times_.front() && starts_with_jump_ ? 1 : 0);
    return;
  }
  if (t >= times_.back()) {
    if (t == times_.back() || after_final_ == AfterFinal::Hold ||
        (after_final_ == AfterFinal::Extrapolate && (zoh_ || n < 2 || ends_with_jump_))) {
      y = values_.col(static_cast<Eigen::Index>(n - 1));
    } else if (after_final_ == AfterFinal::Zero) {
      y.setZero();
    } else {
      const Eigen::Index a = static_cast<Eigen::Index>(n - 2), b = static_cast<Eigen::Index>(n - 1);
      const double w = (t - times_[a]) / (times_[b] - times_[a]);
      y = values_.col(a) + w * (values_.col(b) - values_.col(a));
    }
    return;
  }
  const std::size_t i = interval(t);
  const Eigen::Index a = static_cast<Eigen::Index>(i);
  if (zoh_) {
    y = values_.col(a);
    return;
  }
  const double w = (t - times_[i]) / (times_[i + 1] - times_[i]);
  // y = v_a + w (v_b - v_a), one pass over plain arrays (Eigen's dynamic-size expression costs
  // more than the arithmetic for a few channels); the same operations, so the same bits.
  interpolate_elements(values_.col(a).data(), values_.col(a + 1).data(), w, values_.rows(), y.data());
}

}  // namespace blockrun::blocks
