#include "blocks/sinks/to_workspace.hpp"

#include <new>

#include "blocks/common/elementwise.hpp"
#include "engine/io/matfile.hpp"

namespace blockrun::blocks {

BlockInfo& ToWorkspace::add_log_params(BlockInfo& info) {
  return info
      .param(ParamSpec::strings("labels", nullptr, "column names after t, one per element (default <name>_1 ... <name>_n, "
                                                   "or <name>_r_c for a matrix signal)")
                 .may_be_absent())
      .param(ParamSpec::integer("decimation", 1, "record every d-th hit (the first one included)"))
      .param(ParamSpec::choice("format", {"csv", "mat"}, "csv",
                               "csv: DIR/<name>.csv, streamed; mat: DIR/<name>.mat (level 5), Simulink's structure "
                               "with time, written when the run ends (blockrun --format sets it for every sink)"))
      .input("in", "the signal to record");
}

BlockInfo ToWorkspace::info() {
  BlockInfo info("ToWorkspace", "sinks",
                 "Records its input at each hit: with `blockrun --out DIR` to DIR/<name>.csv (header t,<labels>, "
                 "one row per recorded hit, 17 significant digits; inside subsystems the name is the path "
                 "joined by dots), and through the library API as an Eigen matrix [t, values...]. Memory does "
                 "not grow with the run when logs go to a CSV file. With `format: \"mat\"` (or `blockrun "
                 "--format mat`) the log goes to DIR/<name>.mat instead, a level-5 MAT-file holding one variable "
                 "in Simulink's structure with time: time (N x 1), signals.values (N x n, the CSV's columns), "
                 "signals.dimensions (n), signals.labels (a 1 x n cell of the labels), blockName (the sink's "
                 "path, such as arm/log_q). The variable is the log's name made a valid MATLAB name: every "
                 "character but letters, digits and _ becomes _ (arm.log_q), an x in front of a name that does "
                 "not start with a letter, at most 63 characters. A MAT log is kept in memory, 8 (n + 1) bytes "
                 "per recorded row, and written when the run ends (also after a failed run, up to the failing "
                 "step); writing it takes as much again. Both are set aside before the first step: a MAT log "
                 "too large for memory is refused before the run, with its rows and bytes.");
  return add_log_params(info);
}

ToWorkspace::ToWorkspace(const Params& params) : Block(params), decimation_(params.integer("decimation")) {
  format_ = params.string("format") == "mat" ? LogFormat::Mat : LogFormat::Csv;
  name_ = params.block().substr(params.block().rfind('/') + 1);
  if (params.has("labels")) given_labels_ = params.strings("labels");
  if (decimation_ < 1) throw params.error("decimation", "must be >= 1, found " + std::to_string(decimation_));
  add_input("in", true);
  declare_sink();
}

std::vector<std::string> ToWorkspace::default_labels(const std::string& name, Size s) {
  std::vector<std::string> labels;
  for (int r = 1; r <= s.rows; ++r) {
    if (s.cols == 1) {
      labels.push_back(name + "_" + std::to_string(r));
    } else {
      for (int c = 1; c <= s.cols; ++c) labels.push_back(name + "_" + std::to_string(r) + "_" + std::to_string(c));
    }
  }
  return labels;
}

void ToWorkspace::infer_sizes(SizeContext& sizes) {
  const Size u = sizes.input(0);
  // Asked again with another size (a loop's assumption revised), it starts from the labels given.
  if (given_labels_.empty()) {
    labels_ = default_labels(name_, u);
  } else if (static_cast<int>(given_labels_.size()) != u.count()) {
    throw sizes.input_error(0, "is " + u.str() + " (" + std::to_string(u.count()) + " values) but 'labels' names " +
                                   std::to_string(given_labels_.size()) + " columns");
  } else {
    labels_ = given_labels_;
  }
  row_.assign(u.count(), 0.0);
  count_ = u.count();
  vector_input_ = u.rows == 1 || u.cols == 1;
}

void ToWorkspace::start(RunSetup& setup) {
  to_skip_ = 0;
  const long rows = (setup.hits + decimation_ - 1) / decimation_;
  mat_file_.reset();
  if (setup.log_format.value_or(format_) == LogFormat::Mat && setup.out_dir) {
    // Kept in memory (sized for the whole run before the first step), written by finish() from a
    // column-major copy whose memory is set aside here too: a log too large for memory is refused
    // before the run, not after it (docs/diagram-format.md#mat-file-output).
    mat_file_ = *setup.out_dir / (setup.log_name + ".mat");
    mat_variable_ = matfile::variable_name(setup.log_name);
    const std::size_t columns = labels_.size() + 1;
    const double bytes = static_cast<double>(rows) * static_cast<double>(columns) * sizeof(double);
    try {
      mat_columns_.clear();
      if (bytes > static_cast<double>(mat_columns_.max_size()) * sizeof(double)) throw std::bad_alloc();
      mat_columns_.reserve(static_cast<std::size_t>(rows) * columns);  // address space only, until finish
    } catch (const std::bad_alloc&) {
      mat_columns_ = {};
      throw memory_refusal("the MAT log '" + setup.log_name + "'", rows, columns, bytes,
                           "kept in memory until the run ends and as much again to write the file");
    }
    log_ = &setup.logs->open(setup.log_name, labels_, rows, std::nullopt, true);
    return;
  }
  mat_columns_ = {};
  log_ = &setup.logs->open(setup.log_name, labels_, rows, setup.out_dir, setup.keep_logs_in_memory);
}

// The usual record, a vector into a log kept in memory: the row's place claimed in the memory set
// aside before the run, t and the elements copied there; no stack frame, no call.
void ToWorkspace::record(const Step& step) {
  if (to_skip_ > 0) {
    --to_skip_;
    return;
  }
  to_skip_ = decimation_ - 1;
  if (vector_input_) {
    if (double* row = log_->claim_row()) [[likely]] {
      row[0] = step.t;
      const double* const u = in(0).data();
      const Eigen::Index count = count_;
      for_count(count, [&](auto n) { copy_elements_of<n>(u, count, row + 1); });
      return;
    }
  }
  record_row(step);
}

// Every hit recorded, a vector's elements in their order: the step loop may write the row itself.
Block::PlainRecord ToWorkspace::plain_record() const {
  if (decimation_ != 1 || !vector_input_ || !log_) return {};
  return {log_, in(0).data(), count_};
}

[[gnu::noinline]] void ToWorkspace::record_row(const Step& step) {
  const auto u = in(0);
  if (u.cols() == 1) {
    log_->append(step.t, u.data());
    return;
  }
  std::size_t i = 0;
  for (Eigen::Index r = 0; r < u.rows(); ++r)
    for (Eigen::Index c = 0; c < u.cols(); ++c) row_[i++] = u(r, c);
  log_->append(step.t, row_.data());
}

void ToWorkspace::finish(const RunEnd& end) {
  if (!log_) return;
  log_->flush();
  if (mat_file_) {
    // The rows as columns [t, values...] in the memory set aside before the run.
    const auto rows = log_->rows_in_memory();
    mat_columns_.resize(static_cast<std::size_t>(rows.size()));
    Eigen::Map<Eigen::MatrixXd> columns(mat_columns_.data(), rows.rows(), rows.cols());
    columns = rows;
    matfile::write_structure_with_time(*mat_file_, mat_variable_, columns, labels_, path());
    if (end.files_written) end.files_written->push_back(*mat_file_);
  }
}

}  // namespace blockrun::blocks
