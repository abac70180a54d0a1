#pragma once

#include "engine/block.hpp"
#include "engine/run/log.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// ToWorkspace (in ->), docs/diagram-format.md#44-sinks: records its input at every `decimation`-th hit (the first hit
// included) as one row: t, then the input's elements. `blockrun --out DIR` writes
// DIR/<path joined by dots>.csv, header t,<labels>, 17 significant digits; the library API hands
// the same log over as an Eigen matrix. Default labels: <name>_1 ... <name>_n for a column
// vector; a signal with more than one column is written row by row as <name>_r_c.
// format "mat" (or RunSetup::log_format): the log is kept in memory and written when the run ends
// to DIR/<name>.mat, Simulink's structure with time (engine/io/matfile.hpp), variable
// matfile::variable_name(<name>).
class ToWorkspace : public Block {
 public:
  static BlockInfo info();
  explicit ToWorkspace(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void start(RunSetup& setup) override;
  void record(const Step& step) override;
  PlainRecord plain_record() const override;
  void finish(const RunEnd& end) override;

  // The default column labels of a signal of size `s` logged under `name`.
  static std::vector<std::string> default_labels(const std::string& name, Size s);

 protected:
  // The parameters ToWorkspace and the sinks built on it (Scope) share.
  static BlockInfo& add_log_params(BlockInfo& info);
  const std::vector<std::string>& labels() const { return labels_; }
  Log* log() const { return log_; }

 private:
  std::string name_;
  std::vector<std::string> given_labels_;  // the 'labels' parameter, if any
  std::vector<std::string> labels_;        // the log's: given, or the defaults for the input's size
  long decimation_;
  LogFormat format_ = LogFormat::Csv;
  std::optional<std::filesystem::path> mat_file_;  // this run's DIR/<name>.mat, when the log goes there
  std::string mat_variable_;
  std::vector<double> mat_columns_;  // the MAT log column by column for writing, reserved at start
  long to_skip_ = 0;  // hits left before the next recorded one (decimation)
  Log* log_ = nullptr;
  std::vector<double> row_;  // the input row by row, when it has more than one column
  // A vector input's elements are the row's values in their order: copied straight into the
  // log's memory (a matrix input is taken row by row).
  bool vector_input_ = false;
  Eigen::Index count_ = 0;  // the input's elements

  void record_row(const Step& step);  // the general record: a matrix input, a log on file
};

}  // namespace blockrun::blocks
