// blockrun: run a diagram, check it, or print the block library's documentation (docs/diagram-format.md#6-running-blockrun).
// A thin program over the engine library: every decision is the library's.
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "blockrun.hpp"
#include "tools/cli/control_command.hpp"
#include "tools/cli/stop_on_signals.hpp"
#include "tools/cli/sweep_command.hpp"
#include "tools/cli/terminal_text.hpp"

#ifndef BLOCKRUN_VERSION
#error "BLOCKRUN_VERSION (the CMake project's version) is defined by CMakeLists.txt"
#endif

namespace fs = std::filesystem;
using namespace blockrun;

namespace {


const char* const kUsage = R"(usage:
  blockrun DIAGRAM.json [--out DIR] [--set NAME=VALUE]... [--t-final T] [--seed S] [--format csv|mat] [--plot] [--report] [--quiet]
                        [--save-op T] [--op FILE]
  blockrun --check DIAGRAM.json [--set NAME=VALUE]...
  blockrun --draw DIAGRAM.json [--out DIR]
  blockrun linearize DIAGRAM.json --input BLOCK[.PORT]... --output BLOCK[.PORT]... [--op FILE | --at T] [--out FILE.json|FILE.mat]
  blockrun trim DIAGRAM.json [--free BLOCK[.PORT]...] [--target BLOCK[.PORT]=VALUE...] [--fix BLOCK=VALUE...] [--op FILE | --at T] [--out op.json]
  blockrun sweep SWEEP.json [--out DIR] [--jobs N] [--shard I/M] [--resume] [--plot] [--quiet]
  mpirun --enable-recovery -np P blockrun sweep SWEEP.json [--out DIR] [--jobs N] [--resume]
  blockrun merge DIR... --out DIR
  blockrun --list-blocks
  blockrun --describe TYPE
  blockrun --schema
  blockrun --version

  --out DIR         where logs (DIR/<sink>.csv) and pictures go (default: out/<diagram name>)
  --set NAME=VALUE  override a top-level diagram parameter; VALUE is JSON (--set K=500,
                    --set q0=[1,-1,0.6,0]) or else an expression string (--set K=2*pi)
  --t-final T       end the run at T instead of simulation.t_final
  --seed S          the run's seed for random sources instead of simulation.seed (a whole number >= 0)
  --format csv|mat  every sink's log format: csv (DIR/<sink>.csv) or mat (DIR/<sink>.mat, a
                    MAT-file in Simulink's structure with time); default: each sink's `format`
  --save-op T       also write DIR/op.json, the diagram's state (every block's, continuous and
                    discrete) at the grid time T (docs/diagram-format.md, "Operating points")
  --op FILE         start from the operating point FILE (an op.json) instead of the initial
                    states: the run covers its time T .. t_final, as the uninterrupted run does;
                    its "inputs" (blockrun trim's free inputs) are added at those signals throughout
  --plot            also draw every ToWorkspace log as a Scope would (DIR/<name>.png, .svg)
  --report          also write DIR/index.html: the run as one self-contained interactive page
                    (the diagram's blocks, every log as a zoomable plot, the arm in 3-D)
  --check           validate the diagram and print its solver and execution order (each block's
                    rate and output sizes), without running
  --draw            write a picture of the diagram itself, DIR/<diagram name>.svg
  --quiet           no progress bar and no summary
  sweep             run a sweep file's cases (docs/sweeps.md): DIR/results.csv, one row per case
  --jobs N          sweep: threads (default: the machine's cores, shared among mpirun's processes)
  --shard I/M       sweep: only the cases i with i mod M = I (I from 0), for batch schedulers
  --resume          sweep: run only the cases DIR/journal.csv lacks (a sweep killed or stopped
                    midway), then write DIR/results.csv as an uninterrupted sweep does; refused
                    when the sweep file, the diagram or the files it reads changed since.
                    A sweep stopped by Ctrl-C or SIGTERM prints this command and exits 130 or 143
  merge             join the --out folders of a sweep's shards into DIR/results.csv
  --version         print blockrun's version
exit status: 0 success, 1 a failure during the run (logs up to that step are written), a file
             that could not be written (a full disk: the file and the reason are named) or a
             sweep with failed cases, 2 a diagram, sweep file or command line that is refused,
             130 (Ctrl-C, SIGINT) or 143 (SIGTERM): stopped after the step in progress, every
             log written up to it as a finished run writes it ("stopped at t = ..."); a
             stopped sweep keeps its finished cases and prints the command that resumes
)";

struct Options {
  std::string mode = "run";  // run, check, draw, list, describe, schema, help, version, sweep, merge
  std::string diagram;       // or the sweep file
  std::vector<fs::path> merge_dirs;
  cli::SweepCommand sweep;
  std::string describe_type;
  std::optional<fs::path> out;
  CompileOptions compile;
  std::optional<LogFormat> format;
  bool plot = false;
  bool report = false;
  bool quiet = false;
  std::optional<double> save_op;  // --save-op T
  std::optional<std::string> op;  // --op FILE
};

Error usage_error(const std::string& message, const std::string& hint = {}) {
  Where w;
  w.field = "command line";
  return Error(message, w, hint.empty() ? "see blockrun --help" : hint);
}

// What an option's value is, as the usage writes it: "DIR" for --out.
std::string option_value_name(const std::string& flag) {
  if (flag == "--out") return "DIR";
  if (flag == "--set") return "NAME=VALUE";
  if (flag == "--t-final") return "T";
  if (flag == "--save-op") return "T";
  if (flag == "--op") return "FILE";
  if (flag == "--seed") return "S";
  if (flag == "--format") return "csv|mat";
  if (flag == "--describe") return "TYPE";
  if (flag == "--jobs") return "N";
  if (flag == "--shard") return "I/M";
  return "VALUE";
}

Options parse_arguments(int argc, char** argv) {
  const std::vector<std::string> known = {"--out", "--set", "--t-final", "--seed", "--format", "--plot", "--report", "--check", "--draw", "--list-blocks",
                                          "--describe", "--schema", "--quiet", "--help", "--version", "--jobs", "--shard",
                                          "--resume", "--save-op", "--op"};
  Options o;
  int first = 1;
  if (argc > 1 && (std::string(argv[1]) == "sweep" || std::string(argv[1]) == "merge")) {
    o.mode = argv[1];
    first = 2;
  }
  const bool sweep = o.mode == "sweep";
  const auto only_for = [&](const std::string& flag, bool allowed, const std::string& where) {
    if (!allowed) throw usage_error(flag + " " + where);
  };
  // An option's value; one that is itself an option ("--out --quiet") is refused, so that a
  // forgotten value does not swallow the next option. A negative number ("--t-final -1") is a value.
  auto value_of = [&](int& i, const std::string& flag) -> std::string {
    const std::string usage = flag + " " + option_value_name(flag);
    if (i + 1 >= argc) throw usage_error(flag + " needs a value", usage);
    const std::string value = argv[i + 1];
    if (value.rfind("--", 0) == 0)
      throw usage_error(flag + " needs a value, found the option '" + value + "'",
                        usage + (flag == "--out" ? "; a folder whose name starts with -- is written ./" + value : ""));
    return argv[++i];
  };
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") o.mode = "help";
    else if (a == "--version") o.mode = "version";
    else if (a == "--out") o.out = value_of(i, a);
    else if (a == "--jobs") {
      only_for(a, sweep, "is for blockrun sweep");
      const std::string s = value_of(i, a);
      char* end = nullptr;
      const long jobs = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0' || jobs < 1 || jobs > 4096)
        throw usage_error("--jobs: '" + s + "' is not a number of threads", "--jobs 1, --jobs 8 (default: the machine's cores)");
      o.sweep.jobs = static_cast<int>(jobs);
    } else if (a == "--resume") {
      only_for(a, sweep, "is for blockrun sweep");
      o.sweep.resume = true;
    } else if (a == "--shard") {
      only_for(a, sweep, "is for blockrun sweep");
      const std::string s = value_of(i, a);
      const auto slash = s.find('/');
      char* end1 = nullptr;
      char* end2 = nullptr;
      const std::string is = s.substr(0, slash), ms = slash == std::string::npos ? "" : s.substr(slash + 1);
      const long shard = std::strtol(is.c_str(), &end1, 10), shards = std::strtol(ms.c_str(), &end2, 10);
      if (slash == std::string::npos || is.empty() || ms.empty() || *end1 || *end2 || shards < 1 || shard < 0 || shard >= shards)
        throw usage_error("--shard: '" + s + "' is not I/M with 0 <= I < M",
                          "--shard 0/4 runs the cases 0, 4, 8, ...; a Slurm job array: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT");
      o.sweep.shard = shard;
      o.sweep.shards = shards;
    }
    else if (a == "--set") {
      try {
        o.compile.set(value_of(i, a));
      } catch (const Error& e) {
        throw usage_error(e.message(), e.hint());
      }
    } else if (a == "--t-final") {
      const std::string s = value_of(i, a);
      try {
        o.compile.t_final = evaluate_expression(s);
      } catch (const Error& e) {
        throw usage_error("--t-final: " + e.message());
      }
    } else if (a == "--save-op") {
      const std::string s = value_of(i, a);
      try {
        o.save_op = evaluate_expression(s);
      } catch (const Error& e) {
        throw usage_error("--save-op: " + e.message(), "--save-op T, T a grid time of the run (t_start + k*dt)");
      }
    } else if (a == "--op") {
      o.op = value_of(i, a);
    } else if (a == "--seed") {
      const std::string s = value_of(i, a);
      const bool digits = !s.empty() && s.size() <= 20 && s.find_first_not_of("0123456789") == std::string::npos;
      errno = 0;
      const unsigned long long seed = digits ? std::strtoull(s.c_str(), nullptr, 10) : 0;
      if (!digits || errno == ERANGE)
        throw usage_error("--seed: '" + s + "' is not a whole number >= 0",
                          "the run's seed for random sources: --seed 0, --seed 42, ... (below 2^64)");
      o.compile.seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--format") {
      const std::string s = value_of(i, a);
      if (s == "csv") o.format = LogFormat::Csv;
      else if (s == "mat") o.format = LogFormat::Mat;
      else throw usage_error("--format: '" + s + "' is not a log format", did_you_mean(s, {"csv", "mat"}));
    } else if (a == "--plot") o.plot = true;
    else if (a == "--report") o.report = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--check") o.mode = "check";
    else if (a == "--draw") o.mode = "draw";
    else if (a == "--list-blocks") o.mode = "list";
    else if (a == "--schema") o.mode = "schema";
    else if (a == "--describe") {
      o.mode = "describe";
      o.describe_type = value_of(i, a);
    } else if (a.rfind("-", 0) == 0) {
      throw usage_error("unknown option '" + a + "'", did_you_mean(a, known));
    } else if (o.mode == "merge") {
      o.merge_dirs.emplace_back(a);
    } else if (o.diagram.empty()) {
      o.diagram = a;
    } else {
      throw usage_error("two diagrams given: '" + o.diagram + "' and '" + a + "'", "run one diagram at a time");
    }
  }
  if ((o.mode == "run" || o.mode == "check" || o.mode == "draw") && o.diagram.empty())
    throw usage_error("no diagram given", "blockrun DIAGRAM.json, or blockrun --help");
  if (sweep) {
    if (o.diagram.empty()) throw usage_error("no sweep file given", "blockrun sweep SWEEP.json --out DIR");
    if (!o.compile.overrides.empty() || o.compile.t_final || o.compile.seed || o.format || o.report || o.save_op || o.op)
      throw usage_error("--set, --t-final, --seed, --format, --report, --save-op and --op are for one run, not a sweep",
                        "a sweep's parameters go in its grid or random section; rerun one case with blockrun DIAGRAM.json --seed S --set ...");
    o.sweep.sweep_file = o.diagram;
    o.sweep.out = o.out;
    o.sweep.plot = o.plot;
    o.sweep.quiet = o.quiet;
  }
  if (o.mode == "merge") {
    if (o.merge_dirs.empty()) throw usage_error("nothing to merge", "blockrun merge DIR_0 DIR_1 ... --out DIR");
    if (!o.out) throw usage_error("merge needs --out DIR", "blockrun merge DIR_0 DIR_1 ... --out DIR");
  }
  return o;
}

// A folder given where a diagram (or sweep) file belongs: refused with what the folder holds, the
// .json files in it, or else its folders.
void refuse_folder(const std::string& path, const std::string& what, const std::string& command) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return;
  std::vector<std::string> files, folders;
  for (const auto& entry : fs::directory_iterator(path, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(ec)) folders.push_back(name + "/");
    else if (entry.path().extension() == ".json") files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  std::sort(folders.begin(), folders.end());
  const auto some = [](std::vector<std::string> names) {
    const std::size_t all = names.size();
    if (all > 8) names.resize(8);
    return join(names) + (all > 8 ? ", ... (" + std::to_string(all) + " in all)" : "");
  };
  std::string hint;
  if (!files.empty())
    hint = "it holds " + some(files) + ": " + command + " " + (fs::path(path) / files.front()).string();
  else if (!folders.empty())
    hint = "it holds no .json file; its folders: " + some(folders) + ": " + command + " " +
           (fs::path(path) / folders.front()).string() + "<name>.json";
  else
    hint = "it holds no .json file";
  throw usage_error("'" + path + "' is a folder, not a " + what + " file", hint);
}

// What blockrun is doing, for a failure that is not blockrun's own Error (out of memory).
const char* doing = "reading the command line";

void print_error(const Error& e) {
  std::cerr << "blockrun: " << (e.kind() == Error::Kind::RunFailed ? "run failed: " : "error: ") << cli::terminal_text(e.what()) << "\n";
}

// A progress bar on stderr, only when stderr is a terminal.
std::function<void(long, long)> progress_bar() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](long k, long n) {
    const int width = 40;
    const double f = n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 1.0;
    const int filled = static_cast<int>(f * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  step %ld/%ld", filled, "########################################",
                 width - filled, "", static_cast<int>(f * 100), k, n);
    if (k >= n) std::fprintf(stderr, "\r%*s\r", width + 40, "");
    std::fflush(stderr);
  };
}

// Before the first step: a note when the logs will take more than about 1 GB, with the largest
// logs' rows and columns and how to thin them (docs/diagram-format.md#output-files). A CSV number
// takes about 20 bytes (17 significant digits, sign, point, exponent, comma); a MAT log, which a
// run under blockrun keeps in memory only, 8.
void note_large_logs(const LogBook& logs) {
  struct Planned {
    std::string name;
    long rows;
    std::size_t columns;
    bool csv;
    double bytes;
  };
  std::vector<Planned> planned;
  double total = 0;
  for (const std::string& name : logs.names()) {
    const Log& log = *logs.find(name);
    const std::size_t columns = log.labels().size() + 1;
    const bool csv = log.file().has_value();
    const double bytes = static_cast<double>(log.expected_rows()) * static_cast<double>(columns) * (csv ? 20 : 8);
    planned.push_back({name, log.expected_rows(), columns, csv, bytes});
    total += bytes;
  }
  if (total <= 1e9) return;
  std::stable_sort(planned.begin(), planned.end(), [](const Planned& a, const Planned& b) { return a.bytes > b.bytes; });
  std::vector<std::string> largest;
  for (std::size_t i = 0; i < planned.size() && i < 3; ++i)
    largest.push_back(planned[i].name + ": " + std::to_string(planned[i].rows) + " rows x " +
                      std::to_string(planned[i].columns) + " columns (" + (planned[i].csv ? "CSV" : "MAT") + ")");
  if (planned.size() > 3) largest.push_back("and " + std::to_string(planned.size() - 3) + " more");
  char size[32];
  std::snprintf(size, sizeof size, total >= 1e10 ? "%.0f GB" : "%.1f GB", total / 1e9);
  std::cerr << "blockrun: note: this run will write about " << size << " of logs, " << join(largest)
            << "; to thin a log, give its sink a decimation (every d-th row) or a longer sample_time\n";
}

// What a run builds, left to the end of the process: the OS takes a process's memory back at once,
// whereas freeing a large diagram's document, model and program piece by piece took a sixth of
// loading and compiling it. Reachable from here, so leak checkers say nothing.
struct KeptUntilExit {
  std::shared_ptr<const Diagram> model;
  std::unique_ptr<Simulator> simulator;
};
KeptUntilExit* const kept = new KeptUntilExit;

// Loading and compiling a diagram makes about 50 bytes of small objects for each byte of its file:
// page by page, the kernel's page faults were a third of the time at 10,000 blocks. The heap is
// grown once by that much instead, in huge pages where the kernel has them (as glibc's tunable
// glibc.malloc.hugetlb=1 would): memory is still only taken as it is touched.
void grow_heap_for(const fs::path& diagram) {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(diagram, ec);
  if (ec) return;
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const std::size_t pad = std::clamp<std::uintmax_t>(64 * size, 32 * kHuge, std::uintmax_t{8} << 30);
  mallopt(M_TOP_PAD, static_cast<int>(std::min<std::size_t>(pad, 1u << 30)));
  char* const start = static_cast<char*>(sbrk(0));
  void* held[8];
  int n = 0;
  while (n < 8 && static_cast<char*>(sbrk(0)) == start) held[n++] = std::malloc(64 << 10);  // below mmap's threshold
  char* const end = static_cast<char*>(sbrk(0));
  const auto up = [&](char* p) { return reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1)); };
  char* const from = up(start);
  char* const to = reinterpret_cast<char*>(reinterpret_cast<std::uintptr_t>(end) & ~(kHuge - 1));
  if (to > from) madvise(from, static_cast<std::size_t>(to - from), MADV_HUGEPAGE);
  for (int i = 0; i < n; ++i) std::free(held[i]);
#else
  (void)diagram;
#endif
}

int run(const Options& o, const Registry& registry) {
  grow_heap_for(o.diagram);
  doing = "loading the diagram";
  kept->model = load_diagram(o.diagram, registry);
  const std::shared_ptr<const Diagram>& model = kept->model;
  // An operating point's inputs (a trim's free inputs) are input points held at their values for
  // the whole run (docs/diagram-format.md#operating-points).
  std::vector<OpInput> op_inputs;
  CompileOptions compile_options = o.compile;
  if (o.op) {
    doing = "reading the operating point";
    op_inputs = read_op_inputs(*o.op);
    add_op_input_points(compile_options, op_inputs);
  }
  doing = "compiling the diagram";
  Program program = compile(*model, registry, compile_options);
  apply_op_inputs(program, op_inputs);
  for (const std::string& note : program.notes()) std::cerr << "blockrun: " << note << "\n";
  if (o.mode == "check") {
    std::cout << cli::terminal_text(model->name) << ": " << program.blocks().size() << " blocks, " << program.steps() + 1
              << " steps (dt = " << number_text(program.dt()) << ", t = " << number_text(program.t_start()) << " .. "
              << number_text(program.t_final()) << ")\n"
              << "solver: " << program.solver_description() << "\n"
              << "execution order:\n";
    for (const auto& line : program.execution_order()) std::cout << "  " << line << "\n";
    return kExitOk;
  }
  const fs::path out = o.out.value_or(default_out_dir(model->name));
  kept->simulator = std::make_unique<Simulator>(std::move(program));
  Simulator& simulator = *kept->simulator;
  RunOptions run_options;
  run_options.out_dir = out;
  // Operating points (docs/diagram-format.md#operating-points): both refused before the run.
  if (o.op) {
    doing = "reading the operating point";
    run_options.start = read_op_file(*o.op, simulator);
  }
  std::optional<fs::path> op_written;
  if (o.save_op) {
    Where where;
    where.field = "--save-op";
    const long k = grid_step(simulator.program(), *o.save_op, where);
    const long first = run_options.start ? run_options.start->step : 0;
    if (k < first)
      throw Error("--save-op " + number_text(*o.save_op) + " is before the run starts (t = " +
                      number_text(simulator.program().time(first)) + ", from --op)",
                  where, "save at a time of this run, from its start to t_final");
    simulator.check_restart_step(k, where);
    run_options.save_at = RunOptions::SaveAt{k, [&](const OperatingPoint& op) { op_written = write_op_file(out, simulator, op); }};
  }
  run_options.log_format = o.format;
  if (!o.quiet) run_options.progress = progress_bar();
  run_options.started = note_large_logs;
  // Ctrl-C or SIGTERM: the run ends after the step in progress and is written as a finished one
  // (docs/diagram-format.md#6-running-blockrun).
  const StopRequest& stop = cli::stop_on_signals();
  run_options.stop = &stop;
  doing = "running the diagram";
  RunResult result = simulator.run(run_options);
  if (op_written) result.files.insert(result.files.begin(), *op_written);
  for (const std::string& warning : result.warnings) std::cerr << "blockrun: warning: " << warning << "\n";
  doing = "writing the pictures and the report";
  try {  // after a stop too: the pictures of the logs up to it
    if (o.plot) {
      const auto plotted = plot_logs(simulator.logs(), out);
      result.files.insert(result.files.end(), plotted.begin(), plotted.end());
    }
    if (o.report) result.files.push_back(report::write_report(*model, registry, simulator, result, out));
  } catch (const Error& e) {
    if (e.kind() != Error::Kind::RunFailed) throw;  // no gnuplot, say: refused as before
    if (!result.failure) result.failure = e;        // a picture that could not be written
  }
  const Program& p = simulator.program();
  const double last_logged = p.time(std::max(result.first_step, result.first_step + result.steps_run - 1));
  if (!o.quiet || result.failure) {
    std::cout << cli::terminal_text(model->name) << ": " << result.steps_run << " of " << p.steps() + 1 - result.first_step << " steps (t = " << number_text(p.time(result.first_step))
              << " .. " << number_text(last_logged) << " s, dt = " << number_text(p.dt()) << "), "
              << p.blocks().size() << " blocks, " << result.seconds << " s\n";
    std::cout << "wrote " << result.files.size() << " file" << (result.files.size() == 1 ? "" : "s") << " in "
              << out.string() << "/:\n";
    for (const auto& f : result.files) {
      std::string line = "  " + f.filename().string();
      // The rows on file: after a failed write, only the complete rows that reached it.
      if (const Log* log = simulator.logs().find(f.stem().string()); log && (f.extension() == ".csv" || f.extension() == ".mat"))
        line += "  (" + std::to_string(log->rows_written()) + " rows" + (log->write_failed() ? ", the rest not written" : "") +
                ": t, " + join(log->labels()) + ")";
      if (line.size() > 110) line = line.substr(0, 107) + "...";
      std::cout << line << "\n";
    }
  }
  if (stop.requested())
    std::cerr << (!o.quiet && isatty(STDERR_FILENO) ? "\n" : "") << "blockrun: stopped at t = " << number_text(last_logged) << "\n";
  if (result.failure) {
    print_error(*result.failure);
    return kExitRunFailed;
  }
  if (stop.requested()) return cli::exit_status_after(stop);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, told as a failed write, instead
  // of killing blockrun midway through a row.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    if (argc > 1 && (std::string(argv[1]) == "linearize" || std::string(argv[1]) == "trim")) {
      doing = argv[1];
      return cli::run_control_command(argc, argv, standard_registry());
    }
    const Options o = parse_arguments(argc, argv);
    if (o.mode == "run" || o.mode == "check" || o.mode == "draw") refuse_folder(o.diagram, "diagram", "blockrun");
    if (o.mode == "sweep") refuse_folder(o.diagram, "sweep", "blockrun sweep");
    if (o.mode == "merge") {
      doing = "merging the sweep's results";
      return cli::run_merge_command(o.merge_dirs, *o.out, o.quiet);
    }
    Registry registry = standard_registry();
    if (o.mode == "help") {
      std::cout << kUsage;
      return kExitOk;
    }
    if (o.mode == "version") {
      std::cout << "blockrun " << BLOCKRUN_VERSION << "\n";
      return kExitOk;
    }
    if (o.mode == "list") {
      std::cout << list_blocks(registry);
      return kExitOk;
    }
    if (o.mode == "describe") {
      std::cout << describe_block(registry.get(o.describe_type));
      return kExitOk;
    }
    if (o.mode == "schema") {
      std::cout << diagram_schema(registry).dump(2) << "\n";
      return kExitOk;
    }
    if (o.mode == "draw") {
      doing = "loading the diagram";
      auto model = load_diagram(o.diagram, registry);
      doing = "drawing the diagram";
      const fs::path out = o.out.value_or(default_out_dir(model->name));
      const fs::path picture = draw_diagram(*model, registry, out);
      std::cout << "wrote " << picture.string() << "\n";
      return kExitOk;
    }
    if (o.mode == "sweep") {
      doing = "running the sweep";
      return cli::run_sweep_command(o.sweep, registry, argc, argv);
    }
    return run(o, registry);
  } catch (const Error& e) {
    print_error(e);
    return exit_status(e);
  } catch (const std::exception& e) {  // out of memory, a folder that cannot be made: in words
    std::cerr << "blockrun: error: " << exception_text(e) << " while " << doing << "\n";
    return kExitRefused;
  }
}
