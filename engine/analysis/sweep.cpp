#include "engine/analysis/sweep.hpp"

#include <cstdlib>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>


#include "engine/counter_random.hpp"
#include "engine/io/csv.hpp"
#include "engine/load/json_source.hpp"
#include "engine/names.hpp"
#include "engine/run/log.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/simulator.hpp"
#include "engine/analysis/row_norms.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "engine/analysis/sweep_journal.hpp"

namespace fs = std::filesystem;

namespace blockrun {

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMIX_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(name)) return true;
  return false;
}

namespace {

const std::vector<std::string> kSweepKeys = {"blockrun_sweep", "description", "diagram", "grid", "random", "metrics", "keep_logs"};
const std::vector<std::string> kRandomKeys = {"cases", "seed", "params"};
const std::vector<std::string> kMetricKeys = {"log", "reduce", "columns"};
const std::vector<std::string> kDistributions = {"uniform", "normal"};
const std::vector<std::pair<std::string, Reduction>> kReductions = {
    {"final", Reduction::Final},   {"max", Reduction::Max},       {"min", Reduction::Min},
    {"mean", Reduction::Mean},     {"max_abs", Reduction::MaxAbs}, {"rms", Reduction::Rms},
    {"final_norm", Reduction::FinalNorm}, {"max_norm", Reduction::MaxNorm}, {"rms_norm", Reduction::RmsNorm}};
const std::vector<std::string> kFixedColumns = {"case", "seed", "status", "message"};

std::vector<std::string> reduction_names() {
  std::vector<std::string> names;
  for (const auto& [name, r] : kReductions) names.push_back(name);
  return names;
}

// The size of a grid value or a distribution's bound: -1 for a scalar, n for an array of n numbers.
long value_size(const Json& v) { return v.is_array() ? static_cast<long>(v.size()) : -1; }

// A parameter's value in results.csv: numbers with 17 digits, strings as written.
std::string value_text(const Json& v) {
  if (v.is_number()) return csv_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

// The log `m` names, or an Error naming the logs there are.
const Log& metric_log(const SweepMetric& m, const LogBook& logs) {
  if (const Log* log = logs.find(m.log)) return *log;
  const std::vector<std::string> names = logs.names();
  throw Error("metric '" + m.name + "' names no sink's log: '" + m.log + "'", m.where,
              names.empty() ? "the diagram has no sink (ToWorkspace, Scope) to take figures from"
                            : did_you_mean(m.log, names));
}

// The columns `m` chooses in `log`: their positions in a row of [t, values...].
std::vector<int> metric_columns(const SweepMetric& m, const Log& log) {
  const std::vector<std::string>& labels = log.labels();
  std::vector<int> index;
  if (m.columns.empty()) {
    for (std::size_t j = 0; j < labels.size(); ++j) index.push_back(static_cast<int>(j) + 1);
  } else {
    for (const std::string& c : m.columns) {
      const auto it = std::find(labels.begin(), labels.end(), c);
      if (it == labels.end())
        throw Error("metric '" + m.name + "': the log '" + m.log + "' has no column '" + c + "' (its columns: " +
                        join(labels) + ")",
                    m.where, did_you_mean(c, labels));
      index.push_back(static_cast<int>(it - labels.begin()) + 1);
    }
  }
  if (m.reduce == Reduction::Final && index.size() != 1)
    throw Error("metric '" + m.name + "': 'final' reduces one column, and " + std::to_string(index.size()) +
                    " are chosen",
                m.where, "name the column: \"columns\": [\"" + (labels.empty() ? std::string("x") : labels[0]) + "\"], or use final_norm");
  return index;
}

template <class Rows>
double reduce_rows(Reduction r, const Rows& rows, const std::vector<int>& columns) {
  const Eigen::Index n = rows.rows();
  if (n == 0) return std::nan("");
  const auto square_of_row = [&](Eigen::Index k) {
    double s = 0;
    for (int c : columns) s += rows(k, c) * rows(k, c);
    return s;
  };
  const auto norm_of_row = [&](Eigen::Index k) { return std::sqrt(square_of_row(k)); };
  if (r == Reduction::Final) return rows(n - 1, columns[0]);
  if (r == Reduction::FinalNorm) return norm_of_row(n - 1);
  if (r == Reduction::MaxNorm) {
    // The largest square's root: sqrt is monotonic and correctly rounded, so this is the largest
    // norm, bit for bit, for one root rather than one per row (a NaN stays, as it does there).
    double largest = -INFINITY;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double s = square_of_row(k);
      largest = s > largest || std::isnan(s) ? s : largest;
      if (std::isnan(largest)) break;
    }
    return std::sqrt(largest);
  }
  const bool norms = r == Reduction::MaxNorm || r == Reduction::RmsNorm;
  double acc = r == Reduction::Max || r == Reduction::MaxNorm ? -INFINITY : r == Reduction::Min ? INFINITY : 0.0;
  long count = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (norms) {
      const double norm = norm_of_row(k);
      if (r == Reduction::MaxNorm) acc = norm > acc || std::isnan(norm) ? norm : acc;  // NaN stays
      else acc += norm * norm;
      ++count;
      continue;
    }
    for (int c : columns) {
      const double x = rows(k, c);
      switch (r) {
        case Reduction::Max: acc = x > acc || std::isnan(x) ? x : acc; break;
        case Reduction::Min: acc = x < acc || std::isnan(x) ? x : acc; break;
        case Reduction::MaxAbs: acc = std::abs(x) > acc || std::isnan(x) ? std::abs(x) : acc; break;
        case Reduction::Mean: acc += x; break;
        case Reduction::Rms: acc += x * x; break;
        default: break;
      }
      ++count;
    }
  }
  if (count == 0) return std::nan("");
  switch (r) {
    case Reduction::Mean: return acc / static_cast<double>(count);
    case Reduction::Rms:
    case Reduction::RmsNorm: return std::sqrt(acc / static_cast<double>(count));
    default: return acc;
  }
}

// The metrics that reduce each row's norm (max_norm, rms_norm, final_norm) of the same columns of
// one log kept in memory, in one pass over its rows (reduce_row_norms): each row's sum of squares
// made once for all of them, with the operations of reduce_rows in its order, so each value is
// reduce_rows' bit for bit (docs/sweeps.md: a case costs little beyond its run).
struct NormPass {
  const Log* log;
  const std::vector<int>* columns;
  std::vector<std::pair<std::size_t, Reduction>> metrics;  // (index into the values, reduction)

  void reduce(std::vector<double>& values) const {
    const auto rows = log->rows_in_memory();
    const std::size_t n = static_cast<std::size_t>(rows.rows()), width = static_cast<std::size_t>(rows.cols());
    const double* data = rows.data();
    const bool norms = std::any_of(metrics.begin(), metrics.end(), [](const auto& m) { return m.second != Reduction::FinalNorm; });
    const RowNorms all = norms && n > 0 ? reduce_row_norms(data, n, width, *columns) : RowNorms{};
    for (const auto& [m, r] : metrics) {
      if (n == 0) {
        values[m] = std::nan("");
      } else if (r == Reduction::MaxNorm) {
        values[m] = std::sqrt(all.largest_square);
      } else if (r == Reduction::RmsNorm) {
        values[m] = std::sqrt(all.sum_of_squares / static_cast<double>(n));
      } else {  // FinalNorm
        const double* last = data + (n - 1) * width;
        double s = 0;
        for (int c : *columns) s += last[c] * last[c];
        values[m] = std::sqrt(s);
      }
    }
  }
};

bool reduces_norms(Reduction r) { return r == Reduction::MaxNorm || r == Reduction::RmsNorm || r == Reduction::FinalNorm; }

}  // namespace

// Reads the sweep file with the position of every value, refusing as it goes.
class Sweep::Reader {
 public:
  Reader(Sweep& s, const Registry& registry) : s_(s), registry_(registry) {}

  void read(const std::string& path) {
    doc_ = parse_json_file(path);
    const Json root = doc_->json();
    if (!root.is_object())
      fail("", std::string("a sweep file must be a JSON object, found ") + root.type_name(),
           "a sweep looks like {\"blockrun_sweep\": 1, \"diagram\": \"d.json\", \"grid\": {...}, \"metrics\": {...}}");
    check_keys(root, "", kSweepKeys, "the sweep file");
    if (!root.contains("blockrun_sweep"))
      fail("", "missing \"blockrun_sweep\": 1 (the sweep format's version)");
    if (!root["blockrun_sweep"].is_number_integer() || root["blockrun_sweep"].get<long>() != 1)
      fail("/blockrun_sweep", "unsupported sweep format version " + root["blockrun_sweep"].dump(),
           "this blockrun reads version 1: \"blockrun_sweep\": 1");
    if (!root.contains("diagram") || !root["diagram"].is_string())
      fail(root.contains("diagram") ? "/diagram" : "", "'diagram' must name the diagram file to sweep",
           "\"diagram\": \"../scara/jacobian_transpose.json\" (relative to the sweep file)");
    const fs::path diagram = fs::path(path).parent_path() / root["diagram"].get<std::string>();
    if (!fs::exists(diagram))
      fail("/diagram", "the diagram '" + diagram.string() + "' does not exist", "the path is relative to the sweep file's folder");
    try {
      s_.diagram_ = load_diagram(diagram.string(), registry_);
    } catch (const Error& e) {
      throw e.with_where(where("/diagram"));
    }
    names_ = s_.diagram_->parameters;
    if (root.contains("grid")) grid(root["grid"]);
    if (root.contains("random")) random(root["random"]);
    if (!root.contains("metrics")) fail("", "missing 'metrics': what to keep of each run", "\"metrics\": {\"e_max\": {\"log\": \"log_error\", \"reduce\": \"max_norm\"}}");
    metrics(root["metrics"]);
    if (root.contains("keep_logs")) {
      if (!root["keep_logs"].is_boolean()) fail("/keep_logs", "'keep_logs' must be true or false, found " + root["keep_logs"].dump());
      s_.keep_logs_ = root["keep_logs"].get<bool>();
    }
    check_columns();
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message, const std::string& hint = {}) const {
    throw Error(message, where(pointer), hint);
  }
  Where where(const std::string& pointer) const { return doc_->where(pointer); }

  // Refuses a key of `object` (at `pointer`) that is not in `allowed`.
  void check_keys(const Json& object, const std::string& pointer, const std::vector<std::string>& allowed,
                  const std::string& what) const {
    for (const auto& [key, v] : object.items())
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(pointer_join(pointer, key), "unknown key '" + key + "' in " + what, did_you_mean(key, allowed));
  }

  // A parameter name the diagram declares, once in the sweep.
  void parameter_name(const std::string& name, const std::string& pointer) {
    if (!names_.contains(name)) {
      std::vector<std::string> declared;
      for (const auto& [n, v] : names_.items()) declared.push_back(n);
      fail(pointer, "the diagram '" + s_.diagram_->name + "' has no parameter '" + name + "'",
           declared.empty() ? "it declares no parameters: add \"parameters\": {\"" + name + "\": ...} to it"
                            : did_you_mean(name, declared));
    }
    if (std::find(used_.begin(), used_.end(), name) != used_.end())
      fail(pointer, "the parameter '" + name + "' is swept twice", "give it either a grid or a distribution, not both");
    used_.push_back(name);
  }

  void grid(const Json& g) {
    if (!g.is_object()) fail("/grid", "'grid' must be an object of parameter: [values]", "\"grid\": {\"K\": [100, 200, 400]}");
    for (const auto& [name, values] : g.items()) {
      const std::string p = pointer_join("/grid", name);
      parameter_name(name, p);
      if (!values.is_array() || values.empty())
        fail(p, "the grid of '" + name + "' must be a non-empty array of values", "\"" + name + "\": [100, 200, 400]");
      SweepGridParameter param{name, {}};
      long size = -2;
      for (std::size_t j = 0; j < values.size(); ++j) {
        const Json& v = values[j];
        const std::string pj = pointer_join(p, j);
        if (v.is_array()) {
          for (const Json& x : v)
            if (!x.is_number())
              fail(pj, "a grid value is a number, a string or an array of numbers, found " + v.dump(),
                   "a matrix parameter cannot be swept element by element; sweep a scalar it is built from");
        } else if (!v.is_number() && !v.is_string() && !v.is_boolean()) {
          fail(pj, std::string("a grid value is a number, a string or an array of numbers, found ") + v.type_name());
        }
        if (v.is_number() && !std::isfinite(v.get<double>())) fail(pj, "a grid value must be finite");
        const long n = value_size(v);
        if (size != -2 && n != size)
          fail(pj, "the values of '" + name + "' have different sizes: " + size_text(size) + " and " + size_text(n),
               "every value of a parameter must have the size the diagram expects");
        size = n;
        param.values.push_back(v);
      }
      s_.points_ *= static_cast<long>(param.values.size());
      s_.grid_.push_back(std::move(param));
    }
  }

  static std::string size_text(long n) { return n < 0 ? "a scalar" : "an array of " + std::to_string(n); }

  void random(const Json& r) {
    if (!r.is_object()) fail("/random", "'random' must be an object with cases, seed and params");
    check_keys(r, "/random", kRandomKeys, "'random'");
    if (r.contains("cases")) {
      const Json& c = r["cases"];
      if (!c.is_number_integer() || c.get<long>() < 1)
        fail("/random/cases", "random.cases must be a whole number >= 1, found " + c.dump(), "the draws per grid point");
      s_.draws_ = c.get<long>();
    }
    if (r.contains("seed")) {
      const Json& v = r["seed"];
      if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long>() >= 0))
        fail("/random/seed", "random.seed must be a whole number >= 0, found " + v.dump());
      s_.seed_ = v.get<std::uint64_t>();
    }
    if (!r.contains("params") || !r["params"].is_object() || r["params"].empty())
      fail(r.contains("params") ? "/random/params" : "/random", "random.params must be an object of parameter: distribution",
           "\"params\": {\"q0\": {\"uniform\": [[0.5, -1.2], [1.2, -0.7]]}}");
    for (const auto& [name, spec] : r["params"].items()) distribution(name, spec, pointer_join("/random/params", name));
  }

  void distribution(const std::string& name, const Json& spec, const std::string& p) {
    parameter_name(name, p);
    if (!spec.is_object() || spec.size() != 1)
      fail(p, "a distribution is {\"uniform\": [low, high]} or {\"normal\": [mean, std]}", "\"" + name + "\": {\"uniform\": [0, 1]}");
    const std::string kind = spec.begin().key();
    const std::string pk = pointer_join(p, kind);
    if (std::find(kDistributions.begin(), kDistributions.end(), kind) == kDistributions.end())
      fail(pk, "unknown distribution '" + kind + "'", did_you_mean(kind, kDistributions));
    const bool uniform = kind == "uniform";
    const Json& bounds = spec.begin().value();
    const std::string pair = uniform ? "[low, high]" : "[mean, std]";
    if (!bounds.is_array() || bounds.size() != 2) fail(pk, "'" + kind + "' takes " + pair + ", found " + bounds.dump());
    SweepDistribution d;
    d.name = name;
    d.kind = uniform ? SweepDistribution::Kind::Uniform : SweepDistribution::Kind::Normal;
    const long na = value_size(bounds[0]), nb = value_size(bounds[1]);
    if (na >= 0 && nb >= 0 && na != nb)
      fail(pk, "'" + kind + "' has arrays of different sizes: " + std::to_string(na) + " and " + std::to_string(nb),
           "give " + pair + " as two scalars or two arrays of the parameter's size");
    const long n = std::max(na, nb);
    d.vector = n >= 0;
    if (n == 0) fail(pk, "'" + kind + "' has empty arrays");
    const auto element = [&](int side, long e) {
      const Json& v = bounds[side];
      const Json& x = v.is_array() ? v[static_cast<std::size_t>(e)] : v;
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(pointer_join(pk, side), "'" + kind + "' needs finite numbers, found " + x.dump());
      return x.get<double>();
    };
    for (long e = 0; e < std::max(n, 1L); ++e) {
      const double a = element(0, e), b = element(1, e);
      if (uniform && a > b)
        fail(pk, "uniform's low " + number_text(a) + " is above its high " + number_text(b) +
                     (n >= 0 ? " (element " + std::to_string(e + 1) + ")" : ""),
             "write [low, high]");
      if (!uniform && b < 0)
        fail(pk, "normal's std " + number_text(b) + " is negative" + (n >= 0 ? " (element " + std::to_string(e + 1) + ")" : ""),
             "write [mean, std] with std >= 0");
      d.a.push_back(a);
      d.b.push_back(b);
    }
    s_.random_.push_back(std::move(d));
  }

  void metrics(const Json& m) {
    if (!m.is_object() || m.empty())
      fail("/metrics", "'metrics' must be an object of name: {log, reduce, columns}",
           "\"metrics\": {\"e_max\": {\"log\": \"log_error\", \"reduce\": \"max_norm\"}}");
    for (const auto& [name, spec] : m.items()) {
      const std::string p = pointer_join("/metrics", name);
      if (name.empty() || std::find(kFixedColumns.begin(), kFixedColumns.end(), name) != kFixedColumns.end())
        fail(p, "a metric cannot be named '" + name + "'", "results.csv has columns case, seed, status and message of its own");
      if (!is_block_name(name))
        fail(p, "metric name '" + name + "' may use only letters, digits and _",
             "it names a column of results.csv and --plot's pictures, DIR/sweep_<metric>_...; did you mean '" +
                 as_block_name(name) + "'?");
      if (!spec.is_object()) fail(p, "a metric is {\"log\": SINK, \"reduce\": REDUCTION, \"columns\": [labels]}");
      check_keys(spec, p, kMetricKeys, "metric '" + name + "'");
      SweepMetric metric;
      metric.name = name;
      metric.where = where(p);
      if (!spec.contains("log") || !spec["log"].is_string())
        fail(spec.contains("log") ? pointer_join(p, "log") : p, "metric '" + name + "' needs 'log': the sink's name",
             "a sink inside a subsystem is named by its path joined by dots: \"arm.log_q\"");
      metric.log = spec["log"].get<std::string>();
      if (!spec.contains("reduce") || !spec["reduce"].is_string())
        fail(spec.contains("reduce") ? pointer_join(p, "reduce") : p, "metric '" + name + "' needs 'reduce'",
             "one of: " + join(reduction_names()));
      const std::string reduce = spec["reduce"].get<std::string>();
      const auto r = std::find_if(kReductions.begin(), kReductions.end(), [&](const auto& e) { return e.first == reduce; });
      if (r == kReductions.end())
        fail(pointer_join(p, "reduce"), "unknown reduction '" + reduce + "'", did_you_mean(reduce, reduction_names()));
      metric.reduce = r->second;
      if (spec.contains("columns")) {
        const Json& c = spec["columns"];
        if (!c.is_array() || c.empty()) fail(pointer_join(p, "columns"), "'columns' must be a non-empty array of the log's labels");
        for (const Json& label : c) {
          if (!label.is_string()) fail(pointer_join(p, "columns"), "'columns' names labels (strings), found " + label.dump());
          metric.columns.push_back(label.get<std::string>());
        }
      }
      s_.metrics_.push_back(std::move(metric));
    }
  }

  // The parameter columns and the metrics must not share a name.
  void check_columns() {
    const std::vector<std::string> columns = s_.parameter_columns();
    for (const SweepMetric& m : s_.metrics_)
      if (std::find(columns.begin(), columns.end(), m.name) != columns.end())
        throw Error("metric '" + m.name + "' has the name of a parameter column", m.where, "rename the metric");
  }

  Sweep& s_;
  const Registry& registry_;
  std::shared_ptr<const JsonDocument> doc_;
  Json names_;                       // the diagram's parameters
  std::vector<std::string> used_;    // the parameters the sweep sets
};

Sweep Sweep::load(const std::string& path, const Registry& registry) {
  Sweep s;
  s.file_ = path;
  s.name_ = fs::path(path).stem().string();
  s.registry_ = &registry;
  Reader reader(s, registry);
  reader.read(path);
  for (const SweepDistribution& d : s.random_)
    s.random_keys_.push_back(counter_random::key(s.seed_, 0, "sweep parameter " + d.name));
  s.seed_key_ = counter_random::key(s.seed_, 0, "sweep run seed");

  // The metrics against the logs the diagram opens with case 0's parameters (what runs first), or
  // with the diagram's own when those do not compile (case 0 then fails as a case).
  const auto compiled = [&](bool case0) {
    return std::make_unique<Simulator>(compile(*s.diagram_, registry, case0 ? s.compile_options(0) : CompileOptions{}));
  };
  std::unique_ptr<Simulator> probe;
  try {
    probe = compiled(true);
  } catch (const Error& case0) {
    try {
      probe = compiled(false);
    } catch (const Error&) {
      throw case0;
    }
  }
  (void)s.reduce(probe->open_logs());  // refuses a metric without its log or columns (the logs have no rows yet)
  return s;
}

SweepCase Sweep::case_at(long i) const {
  SweepCase c;
  c.index = i;
  c.seed = counter_random::word(seed_key_, static_cast<std::uint64_t>(i), 0);
  // The grid point: the last parameter varies fastest.
  long point = i / draws_;
  std::vector<std::size_t> at(grid_.size());
  for (std::size_t g = grid_.size(); g-- > 0;) {
    const long n = static_cast<long>(grid_[g].values.size());
    at[g] = static_cast<std::size_t>(point % n);
    point /= n;
  }
  for (std::size_t g = 0; g < grid_.size(); ++g) c.parameters.emplace_back(grid_[g].name, grid_[g].values[at[g]]);
  for (std::size_t p = 0; p < random_.size(); ++p) {
    const SweepDistribution& d = random_[p];
    Json value = Json::array();
    for (std::size_t e = 0; e < d.a.size(); ++e) {
      const auto j = static_cast<std::uint64_t>(i);
      const double x = d.kind == SweepDistribution::Kind::Uniform
                           ? counter_random::uniform(random_keys_[p], j, e, d.a[e], d.b[e])
                           : d.a[e] + d.b[e] * counter_random::normal(random_keys_[p], j, e);
      value.push_back(x);
    }
    c.parameters.emplace_back(d.name, d.vector ? value : value[0]);
  }
  return c;
}

CompileOptions Sweep::compile_options(long i) const {
  SweepCase c = case_at(i);
  CompileOptions options;
  options.overrides = std::move(c.parameters);
  options.seed = c.seed;
  return options;
}

std::vector<double> Sweep::reduce(const LogBook& logs) const {
  std::vector<double> values(metrics_.size());
  std::vector<std::vector<int>> columns(metrics_.size());
  std::vector<NormPass> passes;  // the norms of the same columns of a log in memory, together
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const SweepMetric& m = metrics_[i];
    const Log& log = metric_log(m, logs);
    columns[i] = metric_columns(m, log);
    if (log.kept_in_memory() && reduces_norms(m.reduce)) {
      auto pass = std::find_if(passes.begin(), passes.end(),
                               [&](const NormPass& p) { return p.log == &log && *p.columns == columns[i]; });
      if (pass == passes.end()) pass = passes.insert(passes.end(), NormPass{&log, &columns[i], {}});
      pass->metrics.emplace_back(i, m.reduce);
      continue;
    }
    values[i] = log.kept_in_memory() ? reduce_rows(m.reduce, log.rows_in_memory(), columns[i])
                                     : reduce_rows(m.reduce, log.matrix(), columns[i]);
  }
  for (const NormPass& pass : passes) pass.reduce(values);
  return values;
}

CaseResult Sweep::run_case(long i, const std::optional<fs::path>& logs_dir) const {
  LogBook logs;
  return run_case(i, logs_dir, logs);
}

SweepWorker::SweepWorker() = default;
SweepWorker::~SweepWorker() = default;

namespace {

RunOptions case_run_options(const std::optional<fs::path>& logs_dir, const StopRequest* stop) {
  RunOptions run;
  run.out_dir = logs_dir;
  run.keep_logs_in_memory = true;
  run.pictures = false;
  run.stop = stop;
  return run;
}

}  // namespace

// A case's run on `simulator`, reduced to its result.
void Sweep::finish_case(Simulator& simulator, const RunOptions& run, CaseResult& result) const {
  const RunResult outcome = simulator.run(run);
  if (outcome.stopped) {
    result.stopped = true;
  } else if (outcome.failure) {
    result.message = one_line(outcome.failure->what());
  } else {
    result.metrics = reduce(simulator.logs());
    result.ok = true;
  }
}

CaseResult Sweep::run_case(long i, const std::optional<fs::path>& logs_dir, LogBook& logs, const StopRequest* stop) const {
  const auto started = std::chrono::steady_clock::now();
  CaseResult result;
  result.index = i;
  try {
    Simulator simulator(compile(*diagram_, *registry_, compile_options(i)));
    simulator.adopt_logs(std::move(logs));
    struct GiveBack {  // the logs go back to the thread whatever happens
      Simulator& simulator;
      LogBook& logs;
      ~GiveBack() { logs = simulator.release_logs(); }
    } give_back{simulator, logs};
    finish_case(simulator, case_run_options(logs_dir, stop), result);
  } catch (const std::exception& e) {  // refused parameters, a missing log: this case fails, not the sweep
    result.message = one_line(exception_text(e));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

CaseResult Sweep::run_case(long i, const std::optional<fs::path>& logs_dir, SweepWorker& worker, const StopRequest* stop) const {
  const auto started = std::chrono::steady_clock::now();
  CaseResult result;
  result.index = i;
  try {
    const CompileOptions options = compile_options(i);
    bool set = false;
    if (worker.simulator_) {
      try {
        worker.simulator_->set_parameters(*diagram_, *registry_, options);
        set = true;
      } catch (const Error&) {  // a size changes, or the values are refused: compiling says which
      }
    }
    if (!set) {
      auto compiled = std::make_unique<Simulator>(compile(*diagram_, *registry_, options));
      ++worker.compiles_;
      if (worker.simulator_) compiled->adopt_logs(worker.simulator_->release_logs());
      worker.simulator_ = std::move(compiled);
    }
    finish_case(*worker.simulator_, case_run_options(logs_dir, stop), result);
  } catch (const std::exception& e) {  // refused parameters, a missing log: this case fails, not the sweep
    result.message = one_line(exception_text(e));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::vector<std::string> Sweep::parameter_columns() const {
  std::vector<std::string> columns;
  const auto add = [&](const std::string& name, long size) {
    if (size < 0) columns.push_back(name);
    for (long e = 1; e <= size; ++e) columns.push_back(name + "_" + std::to_string(e));
  };
  for (const SweepGridParameter& g : grid_) add(g.name, value_size(g.values[0]));
  for (const SweepDistribution& d : random_) add(d.name, d.vector ? static_cast<long>(d.a.size()) : -1);
  return columns;
}

std::string Sweep::header() const {
  std::vector<std::string> columns = {"case", "seed"};
  for (const std::string& p : parameter_columns()) columns.push_back(p);
  for (const SweepMetric& m : metrics_) columns.push_back(m.name);
  columns.push_back("status");
  columns.push_back("message");
  return csv_line(columns);
}

std::string Sweep::row(const CaseResult& r) const {
  const SweepCase c = case_at(r.index);
  std::vector<std::string> fields = {std::to_string(r.index), std::to_string(c.seed)};
  for (const auto& [name, value] : c.parameters) {
    if (value.is_array())
      for (const Json& x : value) fields.push_back(value_text(x));
    else
      fields.push_back(value_text(value));
  }
  for (std::size_t m = 0; m < metrics_.size(); ++m)
    fields.push_back(r.ok && m < r.metrics.size() ? csv_number(r.metrics[m]) : std::string());
  fields.push_back(r.ok ? "ok" : "failed");
  fields.push_back(r.ok ? std::string() : r.message);
  return csv_line(fields);
}

std::vector<long> shard_cases(long cases, long shard, long shards) {
  std::vector<long> out;
  for (long i = shard; i < cases; i += shards) out.push_back(i);
  return out;
}

int machine_cores() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

void run_cases(const Sweep& sweep, int jobs, const std::function<long()>& next,
               const std::function<void(CaseResult&&)>& done, const std::optional<fs::path>& logs_root,
               const StopRequest* stop_request) {
  std::mutex lock;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  const auto work = [&](int thread) {
    SweepWorker worker;  // this thread's compiled diagram, case after case
    try {
      while (!stop && !(stop_request && stop_request->requested())) {
        const long i = next();
        if (i < 0) return;
        std::optional<fs::path> logs_dir;
        if (logs_root) logs_dir = *logs_root / ("case_" + std::to_string(i));
        CaseResult r = sweep.run_case(i, logs_dir, worker, stop_request);
        if (r.stopped) return;
        r.worker = std::to_string(thread);
        std::lock_guard<std::mutex> guard(lock);
        done(std::move(r));
      }
    } catch (...) {
      std::lock_guard<std::mutex> guard(lock);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, jobs); ++t) threads.emplace_back(work, t);
  work(0);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

SweepQueue::SweepQueue(std::vector<long> cases, std::function<void(long, long, long)> progress, SweepJournal* journal)
    : cases_(std::move(cases)), progress_(std::move(progress)), journal_(journal), results_(cases_.size()) {
  for (std::size_t k = 0; k < cases_.size(); ++k) position_.emplace(cases_[k], k);
}

long SweepQueue::next() {
  const std::size_t k = next_++;
  return k < cases_.size() ? cases_[k] : -1;
}

void SweepQueue::done(CaseResult&& r) {
  std::lock_guard<std::mutex> guard(lock_);
  if (journal_) journal_->append(r);  // on disk before anything else is told of it
  ++finished_;
  if (!r.ok) ++failed_;
  results_[position_.at(r.index)] = std::move(r);
  if (progress_) progress_(finished_, static_cast<long>(cases_.size()), failed_);
}

std::vector<CaseResult> SweepQueue::results() && {
  std::vector<CaseResult> out = std::move(results_);
  out.erase(std::remove_if(out.begin(), out.end(), [](const CaseResult& r) { return r.index < 0; }), out.end());
  return out;
}

std::vector<CaseResult> run_sweep(const Sweep& sweep, const SweepOptions& options) {
  std::vector<long> cases = options.cases ? *options.cases : shard_cases(sweep.cases(), options.shard, options.shards);
  const long threads = std::min<long>(options.jobs > 0 ? options.jobs : machine_cores(),
                                      std::max<long>(1, static_cast<long>(cases.size())));
  SweepQueue queue(std::move(cases), options.progress, options.journal);
  run_cases(
      sweep, static_cast<int>(threads), [&] { return queue.next(); }, [&](CaseResult&& r) { queue.done(std::move(r)); },
      options.logs_root, options.stop);
  return std::move(queue).results();
}

}  // namespace blockrun
