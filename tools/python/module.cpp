// blockrun._blockrun, the extension under `import blockrun` (docs/python.md): a thin layer over
// the library's public API (blockrun.hpp, the sweeps). The decisions are the library's, as they
// are the command line's: the same diagrams, the same results bit for bit, the same messages.
// Logs cross as NumPy arrays over the logs' own memory, and runs release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "blockrun.hpp"
#include "engine/analysis/linearize.hpp"
#include "engine/analysis/sweep.hpp"
#include "engine/analysis/sweep_journal.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "engine/analysis/trim.hpp"
#include "engine/io/text_file.hpp"
#include "tools/python/python_block.hpp"

#ifndef BLOCKRUN_VERSION
#error "BLOCKRUN_VERSION (the CMake project's version) is defined by CMakeLists.txt"
#endif

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace blockrun;

namespace {

// ---- The block types: the standard library's and those registered from Python. -------------

// Kept to the end of the process and never freed: it holds Python classes, which must not be
// dropped once the interpreter is gone. A diagram keeps the registry it was loaded with, so
// registering a type later changes nothing under it.
struct Types {
  std::vector<BlockInfo> python;  // in the order registered; a name registered again replaces it
  std::shared_ptr<const Registry> registry = std::make_shared<Registry>(standard_registry());
};
Types& types() {
  static Types* const kept = new Types;
  return *kept;
}
std::shared_ptr<const Registry> registry() { return types().registry; }

void register_type(python::PythonBlockType type) {
  Types& t = types();
  if (t.registry->find(type.name) && std::none_of(t.python.begin(), t.python.end(), [&](const BlockInfo& i) { return i.type == type.name; }))
    throw Error("block type '" + type.name + "' is one of blockrun's own", {}, "register the class under another name: blockrun.register(cls, name=\"My" + type.name + "\")");
  BlockInfo info = python::python_block_info(std::move(type));
  auto again = std::find_if(t.python.begin(), t.python.end(), [&](const BlockInfo& i) { return i.type == info.type; });
  if (again != t.python.end()) *again = std::move(info);  // a notebook's cell run again
  else t.python.push_back(std::move(info));
  auto next = std::make_shared<Registry>(standard_registry());
  for (const BlockInfo& i : t.python) next->add(i);
  t.registry = std::move(next);
}

// ---- Errors: blockrun.DiagramError and blockrun.RunError (the Python layer defines them). -----

PyObject* diagram_error_type = nullptr;
PyObject* run_error_type = nullptr;

py::object text_or_none(const std::string& s) { return s.empty() ? py::none() : py::object(py::str(s)); }
py::object number_or_none(int n) { return n > 0 ? py::object(py::int_(n)) : py::none(); }

// The exception for `e`: str(e) is the message blockrun prints after "blockrun: error: " (or
// "run failed: "), with its attributes. A run failure's step and time are those its message names.
py::object exception_for(const Error& e, const py::object& result = py::none()) {
  const bool run = e.kind() == Error::Kind::RunFailed;
  py::dict attributes;
  const Where& w = e.where();
  attributes["file"] = text_or_none(w.file);
  attributes["line"] = number_or_none(w.line);
  attributes["column"] = number_or_none(w.column);
  attributes["block"] = text_or_none(w.block);
  attributes["port"] = text_or_none(w.port);
  attributes["parameter"] = text_or_none(w.parameter);
  attributes["hint"] = text_or_none(e.hint());
  if (run) {
    static const std::regex at(R"( at step (\d+) \(t = ([^)]+)\))");
    std::smatch m;
    const std::string& message = e.message();
    py::object step = py::none(), time = py::none();
    for (auto it = std::sregex_iterator(message.begin(), message.end(), at); it != std::sregex_iterator(); ++it) m = *it;
    if (!m.empty()) {
      step = py::int_(std::stol(m[1].str()));
      time = py::float_(std::strtod(m[2].str().c_str(), nullptr));
    }
    attributes["step"] = step;
    attributes["time"] = time;
    attributes["result"] = result;
  }
  py::handle type = run ? run_error_type : diagram_error_type;
  if (!type) type = run ? PyExc_RuntimeError : PyExc_ValueError;
  return type(py::str(e.what()), **attributes);
}

[[noreturn]] void raise(const Error& e, const py::object& result = py::none()) {
  py::object exception = exception_for(e, result);
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exception.ptr())), exception.ptr());
  throw py::error_already_set();
}

// ---- Options from Python's arguments, as the command line's. ---------------------------------

// set={"K": 500, "q0": [1, -1, 0.6, 0], "K2": "2*pi"}: each value as JSON (NumPy arrays and
// numbers as their lists and numbers), a string kept as a string (an expression, a word), as
// `--set NAME=VALUE` takes them.
// A finite float or an int that fits 64 bits, as the JSON json.dumps would write of it (a float's
// repr reads back as the same double), without the round trip: most values a sweep or a notebook
// sets. Anything else: nothing.
std::optional<Json> plain_number(const py::handle& value) {
  if (PyFloat_CheckExact(value.ptr())) {
    const double x = PyFloat_AS_DOUBLE(value.ptr());
    if (std::isfinite(x)) return Json(x);
  } else if (PyLong_CheckExact(value.ptr())) {
    int overflow = 0;
    const long long n = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (!overflow && !(n == -1 && PyErr_Occurred()))
      return n >= 0 ? Json(static_cast<std::uint64_t>(n)) : Json(static_cast<std::int64_t>(n));
    PyErr_Clear();
  }
  return std::nullopt;
}

CompileOptions compile_options(const py::object& set, const py::object& t_final, const py::object& seed) {
  CompileOptions o;
  if (!set.is_none()) {
    py::object dumps;
    for (const auto& [key, value] : py::dict(set)) {
      if (std::optional<Json> number = plain_number(value)) {
        o.overrides.emplace_back(std::string(py::str(key)), std::move(*number));
        continue;
      }
      if (!dumps) dumps = py::module_::import("json").attr("dumps");
      py::object plain = py::reinterpret_borrow<py::object>(value);
      if (py::hasattr(plain, "tolist")) plain = plain.attr("tolist")();
      Json json;
      try {
        json = Json::parse(std::string(py::str(dumps(plain))));
      } catch (const py::error_already_set&) {
        Where w;
        w.field = "set";
        throw Error("'" + std::string(py::str(key)) + "': a " + std::string(py::str(py::type::handle_of(value).attr("__name__"))) +
                        " is not a parameter value", w, "a number, a list of numbers (or a NumPy array), a bool or a string");
      }
      if (json.is_number_float() && !std::isfinite(json.get<double>())) {
        Where w;
        w.field = "set";
        throw Error("'" + std::string(py::str(key)) + "' is not finite", w, "a finite number");
      }
      o.overrides.emplace_back(std::string(py::str(key)), std::move(json));
    }
  }
  if (!t_final.is_none()) o.t_final = t_final.cast<double>();
  if (!seed.is_none()) {
    const py::int_ s = py::int_(seed);
    if (s < py::int_(0) || s >= py::int_(1).attr("__lshift__")(64)) {
      Where w;
      w.field = "seed";
      throw Error("'" + std::string(py::str(seed)) + "' is not a whole number >= 0", w,
                  "the run's seed for random sources: seed=0, seed=42, ... (below 2^64)");
    }
    o.seed = s.cast<std::uint64_t>();
  }
  return o;
}

RunOptions run_options(const py::object& out) {
  RunOptions o;
  if (!out.is_none()) o.out_dir = fs::path(py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>());
  o.keep_logs_in_memory = true;
  return o;
}

// ---- Results: the logs of one run, as NumPy arrays over their memory. ------------------------

struct PyLog {
  std::shared_ptr<const LogBook> book;  // keeps the memory the arrays show
  const Log* log;

  // Column 0 (t), or columns 1.. (the values), read-only views of the rows in memory.
  py::array view(bool time) const {
    const auto rows = log->rows_in_memory();
    auto* held = new std::shared_ptr<const LogBook>(book);
    py::capsule base(held, [](void* p) { delete static_cast<std::shared_ptr<const LogBook>*>(p); });
    const py::ssize_t n = rows.rows(), width = rows.cols(), row_bytes = width * static_cast<py::ssize_t>(sizeof(double));
    py::array a = time ? py::array_t<double>({n}, {row_bytes}, rows.data(), base)
                       : py::array_t<double>({n, width - 1}, {row_bytes, static_cast<py::ssize_t>(sizeof(double))}, rows.data() + 1, base);
    a.attr("setflags")(py::arg("write") = false);
    return a;
  }
};

// The run's event log (docs/diagram-format.md#events): (t, block, event, detail) per event, in
// time order, as DIR/events.csv has them.
py::list events_of(const RunResult& run) {
  py::list events;
  for (const Event& e : run.events) events.append(py::make_tuple(e.t, e.block, e.event, e.detail));
  return events;
}

// Where a compiled diagram's dropped Results leave their logs' memory, for its next run to fill
// rather than fault in fresh pages (Simulator::adopt_logs): one LogBook, the last one dropped.
struct LogRecycler {
  std::mutex lock;
  std::optional<LogBook> spare;
};

// The logs of a run, shared by its Result and the arrays over them; once the last of those is
// gone, their memory goes back to `recycler` while the compiled diagram is there.
std::shared_ptr<const LogBook> shared_logs(LogBook logs, const std::shared_ptr<LogRecycler>& recycler) {
  std::weak_ptr<LogRecycler> to = recycler;
  return std::shared_ptr<const LogBook>(new LogBook(std::move(logs)), [to](const LogBook* book) {
    std::unique_ptr<LogBook> owned(const_cast<LogBook*>(book));
    if (const auto r = to.lock()) {
      std::lock_guard<std::mutex> hold(r->lock);
      if (!r->spare) r->spare.emplace(std::move(*owned));
    }
  });
}

struct PyResult {
  std::shared_ptr<const LogBook> book;
  RunResult run;
  std::string diagram;

  PyLog get(const std::string& name) const {
    const Log* log = book->find(name);
    if (!log) {
      Where w;
      w.field = "result";
      throw Error("no log named '" + name + "'", w, did_you_mean(name, book->names()));
    }
    return {book, log};
  }
};

// What a finished run gives: its Result, or RunError (with the Result) when it failed midway.
PyResult result_of(RunResult run, LogBook logs, const std::string& diagram, const std::shared_ptr<LogRecycler>& recycler = {}) {
  PyResult r{shared_logs(std::move(logs), recycler), std::move(run), diagram};
  if (r.run.failure) {
    const Error failure = *r.run.failure;
    raise(failure, py::cast(std::move(r)));
  }
  return r;
}

// ---- Ctrl-C: KeyboardInterrupt with the logs up to the step it stopped at. -------------------

// A run on Python's main thread, while Python's SIGINT handler is its own (KeyboardInterrupt):
// Ctrl-C asks the run to stop after the step in progress (RunOptions::stop), the run ends as a
// stopped one does (its logs written up to that step), and KeyboardInterrupt is raised with its
// Result as `result` (docs/python.md#ctrl-c). Made and ended with the GIL held.
class Interruptible {
 public:
  Interruptible() {
    if (active_) return;  // a run inside a run (a Python block's): the outer one listens
    const Python& python = functions();
    if (PyThread_get_thread_ident() != main_thread_ident(python)) return;
    if (!python.getsignal(SIGINT).is(python.default_int_handler)) return;
    stop_.clear();
    struct sigaction on_interrupt {};
    on_interrupt.sa_handler = [](int number) { stop_.request(number); };
    sigemptyset(&on_interrupt.sa_mask);
    if (sigaction(SIGINT, &on_interrupt, &python_) != 0) return;
    active_ = mine_ = true;
  }
  ~Interruptible() {
    if (!mine_) return;
    sigaction(SIGINT, &python_, nullptr);
    active_ = false;
  }
  Interruptible(const Interruptible&) = delete;
  Interruptible& operator=(const Interruptible&) = delete;

  const StopRequest* stop() const { return mine_ ? &stop_ : nullptr; }
  bool interrupted() const { return mine_ && stop_.requested(); }

  // KeyboardInterrupt, with the stopped run's Result as `result`.
  [[noreturn]] static void raise(py::object result, double t) {
    py::object e = py::module_::import("builtins").attr("KeyboardInterrupt")("the run was interrupted after t = " + number_text(t));
    e.attr("result") = std::move(result);
    PyErr_SetObject(PyExc_KeyboardInterrupt, e.ptr());
    throw py::error_already_set();
  }

 private:
  // What the test above calls, looked up once (importing each run costs more than a short run's
  // bookkeeping): kept to the end of the process, as the registry's Python classes are.
  struct Python {
    py::object main_thread, getsignal, default_int_handler;
  };
  static const Python& functions() {
    static const Python* const kept = [] {
      // _signal's getsignal: signal.getsignal wraps it to make enums, by a ValueError raised and caught.
      const py::module_ threading = py::module_::import("threading"), signal = py::module_::import("_signal");
      return new Python{threading.attr("main_thread"), signal.attr("getsignal"), signal.attr("default_int_handler")};
    }();
    return *kept;
  }
  // threading.main_thread()'s ident, asked again only in a new process (a fork's child has its own).
  static unsigned long main_thread_ident(const Python& python) {
    static pid_t asked_in = -1;
    static unsigned long ident = 0;
    if (const pid_t now = getpid(); now != asked_in) {
      ident = python.main_thread().attr("ident").cast<unsigned long>();
      asked_in = now;
    }
    return ident;
  }

  static inline StopRequest stop_;
  static inline bool active_ = false;  // under the GIL
  bool mine_ = false;
  struct sigaction python_ {};
};

// ---- Diagrams and compiled diagrams. ---------------------------------------------------------

struct PyDiagram {
  std::shared_ptr<const Diagram> model;
  std::shared_ptr<const Registry> registry;
};

// A compiled diagram: run again and again from its initial states, or stepped. One thread at a
// time (the lock is taken with the GIL released, so that a Python block's call in a run can take it).
struct PySimulation {
  PyDiagram diagram;
  std::unique_ptr<Simulator> simulator;
  CompileOptions compiled;  // what it was compiled with, and the values sim.set() gave since
  RunOptions options;
  std::mutex lock;
  double time = 0;
  std::shared_ptr<LogRecycler> recycler = std::make_shared<LogRecycler>();

  // Before a run begins: the memory of the logs of a Result dropped since, if any.
  void reuse_logs() {
    std::optional<LogBook> spare;
    {
      std::lock_guard<std::mutex> hold(recycler->lock);
      spare.swap(recycler->spare);
    }
    if (spare) simulator->adopt_logs(std::move(*spare));
  }
  // The logs of the run that ended, for its Result; the simulator keeps none.
  LogBook hand_over_logs() {
    LogBook logs = simulator->release_logs();
    simulator->adopt_logs(LogBook{});
    return logs;
  }

  // Runs a whole run (one started by advance_to is ended first), the logs handed to its Result.
  std::pair<RunResult, LogBook> run_once(const StopRequest* stop) {
    std::lock_guard<std::mutex> hold(lock);
    if (simulator->running()) simulator->end();
    reuse_logs();
    RunOptions run = options;
    run.stop = stop;
    RunResult r = simulator->run(run);
    time = simulator->program().time(r.first_step + std::max(0L, r.steps_run - 1));  // steps_run counts from an op's step
    return {std::move(r), hand_over_logs()};
  }
};

std::shared_ptr<PySimulation> compile_diagram(const PyDiagram& d, const py::object& set, const py::object& t_final,
                                              const py::object& seed, const py::object& out, const py::object& op) {
  CompileOptions options = compile_options(set, t_final, seed);
  auto s = std::make_shared<PySimulation>();
  s->diagram = d;
  s->options = run_options(out);
  const std::optional<std::string> op_file =
      op.is_none() ? std::nullopt : std::optional<std::string>(py::str(py::module_::import("os").attr("fspath")(op)));
  {
    py::gil_scoped_release nogil;
    // An operating point (docs/diagram-format.md#operating-points): every run starts from its
    // states, its inputs held at their values, as `blockrun --op` runs.
    std::vector<OpInput> op_inputs;
    if (op_file) {
      op_inputs = read_op_inputs(*op_file);
      add_op_input_points(options, op_inputs);
    }
    Program program = compile(*d.model, *d.registry, options);
    apply_op_inputs(program, op_inputs);
    s->simulator = std::make_unique<Simulator>(std::move(program));
    if (op_file) s->options.start = read_op_file(*op_file, *s->simulator);
  }
  s->compiled = std::move(options);
  s->time = s->simulator->program().time(s->options.start ? s->options.start->step : 0);
  return s;
}

// sim.set(K=500), sim.set({"K": 500}): new values for the top-level parameters of a compiled
// diagram, kept for its next runs, with no second compile (Simulator::set_parameters); a value
// that changes a signal's size is refused (DiagramError) and nothing is changed. A run that
// advance_to started is ended first, as run() ends it.
void set_simulation(PySimulation& s, const py::object& values) {
  CompileOptions next = s.compiled;
  for (auto& [name, value] : compile_options(values, py::none(), py::none()).overrides) {
    auto same = std::find_if(next.overrides.begin(), next.overrides.end(), [&](const auto& o) { return o.first == name; });
    if (same != next.overrides.end()) same->second = std::move(value);
    else next.overrides.emplace_back(std::move(name), std::move(value));
  }
  py::gil_scoped_release nogil;
  std::lock_guard<std::mutex> hold(s.lock);
  if (s.simulator->running()) s.simulator->end();
  s.simulator->set_parameters(*s.diagram.model, *s.diagram.registry, next);
  s.compiled = std::move(next);
}

PyResult run_simulation(PySimulation& s, const py::object& set) {
  if (!set.is_none()) set_simulation(s, set);
  std::pair<RunResult, LogBook> done;
  Interruptible ctrl_c;
  {
    py::gil_scoped_release nogil;
    done = s.run_once(ctrl_c.stop());
  }
  const bool interrupted = ctrl_c.interrupted() && done.first.stopped;
  PyResult result = result_of(std::move(done.first), std::move(done.second), s.diagram.model->name, s.recycler);
  if (interrupted) Interruptible::raise(py::cast(std::move(result)), s.time);
  return result;
}

// The largest step k with t_k <= t (to a millionth of a step, so that advance_to(1.5) on a grid of
// 0.1 s runs step 15), at most N.
long step_at(const Program& p, double t) {
  const double k = std::floor((t - p.t_start()) / p.dt() + 1e-6);
  return static_cast<long>(std::min<double>(k, static_cast<double>(p.steps())));
}

// Ctrl-C (docs/python.md#ctrl-c) pauses it after the step in progress: KeyboardInterrupt, with
// the run kept where it stopped (sim.time), for advance_to, signal() and end() to go on from.
void advance_simulation(PySimulation& s, double t) {
  std::optional<std::pair<RunResult, LogBook>> failed;
  bool paused = false;
  Interruptible ctrl_c;
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> hold(s.lock);
    Simulator& sim = *s.simulator;
    if (!sim.running()) {
      s.reuse_logs();
      sim.begin(s.options);
    }
    const long k = step_at(sim.program(), t);
    if (k >= sim.next_step()) {
      const bool goes_on = ctrl_c.stop() ? sim.advance_to(k, *ctrl_c.stop()) : sim.advance_to(k);
      if (!goes_on) {
        RunResult r = sim.end();
        failed.emplace(std::move(r), s.hand_over_logs());
      } else {
        paused = sim.next_step() <= k;
      }
    }
    if (sim.next_step() > 0) s.time = sim.program().time(std::min(sim.next_step() - 1, sim.program().steps()));
  }
  if (failed) result_of(std::move(failed->first), std::move(failed->second), s.diagram.model->name, s.recycler);
  if (paused) Interruptible::raise(py::none(), s.time);
}

PyResult end_simulation(PySimulation& s) {
  std::pair<RunResult, LogBook> done;
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> hold(s.lock);
    Simulator& sim = *s.simulator;
    if (!sim.running()) {
      s.reuse_logs();
      sim.begin(s.options);
    }
    done.first = sim.end();
    done.second = s.hand_over_logs();
  }
  return result_of(std::move(done.first), std::move(done.second), s.diagram.model->name, s.recycler);
}

// sim.signal("block.port"): the output's value now, as the Python blocks see signals (a 1x1 as a
// float, an n x 1 as a 1-D array, a matrix as a 2-D array). "block" alone: its only output.
py::object signal_value(PySimulation& s, const std::string& name) {
  std::vector<double> values;
  Size size;
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> hold(s.lock);
    const Program& p = s.simulator->program();
    const auto dot = name.rfind('.');
    std::string block = name, port;
    const ProgramBlock* b = p.find(name);
    if (!b && dot != std::string::npos) {
      block = name.substr(0, dot);
      port = name.substr(dot + 1);
      b = p.find(block);
    }
    Where w;
    w.field = "signal";
    if (!b) {
      std::vector<std::string> paths;
      for (const ProgramBlock& pb : p.blocks()) paths.push_back(pb.path);
      throw Error("no block named '" + block + "'", w, did_you_mean(block, paths));
    }
    const Block& blk = *b->block;
    std::vector<std::string> ports;
    for (int o = 0; o < blk.output_count(); ++o) ports.push_back(blk.output_port(o).name);
    int found = -1;
    if (port.empty() && ports.size() == 1) found = 0;
    for (int o = 0; o < blk.output_count() && found < 0; ++o)
      if (ports[o] == port) found = o;
    if (found < 0) {
      w.block = b->path;
      w.type = b->type;
      if (port.empty()) throw Error("name one of its outputs", w, "'" + b->path + "." + (ports.empty() ? "out" : ports.front()) + "'; outputs: " + join(ports));
      throw Error("no output named '" + port + "'", w, did_you_mean(port, ports));
    }
    size = BlockAccess::output_size(blk, found);
    const double* data = BlockAccess::output_data(blk, found);
    values.assign(data, data + size.count());
  }
  if (size.is_scalar()) return py::float_(values[0]);
  if (size.cols == 1) return py::array_t<double>(size.rows, values.data());
  py::array_t<double, py::array::f_style> a({size.rows, size.cols});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

PyDiagram load_file(const std::string& path) {
  PyDiagram d{nullptr, registry()};
  py::gil_scoped_release nogil;
  d.model = load_diagram(path, *d.registry);
  return d;
}

// loads(text, base=): `file` ("<string>" in `base`) names the text in messages and is where its
// relative paths start.
PyDiagram load_text(const std::string& text, const std::string& file) {
  PyDiagram d{nullptr, registry()};
  py::gil_scoped_release nogil;
  d.model = load_diagram_text(text, file, *d.registry);
  return d;
}

// ---- Sweeps: results.csv's header and rows (the Python layer makes columns of them). ---------

// Ctrl-C (on the main thread) hands out no further case, as it does to `blockrun sweep`
// (docs/sweeps.md#nothing-finished-is-lost): the rows are then those of the cases that finished,
// and `interrupted` says so. With `out`, each finished case is in DIR/journal.csv as it ends, and
// results.csv is written only by a sweep that finished, as the command line does.
py::tuple sweep_rows(const std::string& path, int jobs, const py::object& out) {
  std::vector<std::string> rows;
  std::string header;
  std::optional<fs::path> dir;
  if (!out.is_none()) dir = fs::path(py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>());
  bool interrupted = false;
  long cases = 0;
  Interruptible ctrl_c;
  {
    py::gil_scoped_release nogil;
    const Sweep sweep = Sweep::load(path, *registry());
    SweepOptions options;
    options.jobs = jobs;
    options.stop = ctrl_c.stop();
    std::optional<SweepJournal> journal;
    if (dir) {
      write_sweep_shard_info(sweep, *dir);
      journal.emplace(SweepJournal::start(sweep, *dir));
      options.journal = &*journal;
    }
    const std::vector<CaseResult> results = run_sweep(sweep, options);
    cases = sweep.cases();
    interrupted = ctrl_c.interrupted() && static_cast<long>(results.size()) < cases;
    if (dir && !interrupted) write_sweep_results(sweep, results, *dir);
    header = sweep.header();
    for (const CaseResult& r : results) rows.push_back(sweep.row(r));
  }
  return py::make_tuple(header, rows, interrupted, cases);
}

// ---- Control design: linearize and trim (docs/python.md#control-design), as the commands. ------

py::array_t<double> numpy_matrix(const Eigen::MatrixXd& M) {
  py::array_t<double> a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  auto view = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) view(i, j) = M(i, j);
  return a;
}

py::array_t<double> numpy_vector(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

// op= (a path, op.json) and at= (a grid time): at most one.
OperatingPointChoice point_choice(const py::object& op, const py::object& at) {
  OperatingPointChoice point;
  if (!op.is_none()) point.op_file = py::str(py::module_::import("os").attr("fspath")(op)).cast<std::string>();
  if (!at.is_none()) point.at = at.cast<double>();
  if (point.op_file && point.at) {
    Where w;
    w.field = "op";
    throw Error("both at= and op= give the operating point", w, "give one: at=T or op=\"op.json\"");
  }
  return point;
}

py::dict linearize_diagram(const PyDiagram& d, const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                           const py::object& op, const py::object& at, const py::object& set) {
  const CompileOptions options = compile_options(set, py::none(), py::none());
  const OperatingPointChoice point = point_choice(op, at);
  LinearModel lin;
  {
    py::gil_scoped_release nogil;
    PointModel model(*d.model, *d.registry, options, inputs, outputs, point);
    lin = linearize(model);
  }
  py::dict r;
  r["A"] = numpy_matrix(lin.A);
  r["B"] = numpy_matrix(lin.B);
  r["C"] = numpy_matrix(lin.C);
  r["D"] = numpy_matrix(lin.D);
  r["sample_time"] = lin.sample_time;
  r["states"] = lin.states;
  r["inputs"] = lin.inputs;
  r["outputs"] = lin.outputs;
  r["t"] = lin.t;
  return r;
}

// trim(d, free=[...], targets={"B.P": value}, fix={"B": value}, ...): the values as numbers or lists.
py::dict trim_diagram(const PyDiagram& d, const std::vector<std::string>& free,
                      const std::vector<std::pair<std::string, std::vector<double>>>& targets,
                      const std::vector<std::pair<std::string, std::vector<double>>>& fixed, const py::object& op,
                      const py::object& at, const py::object& set, const py::object& out) {
  const CompileOptions options = compile_options(set, py::none(), py::none());
  const OperatingPointChoice point = point_choice(op, at);
  std::optional<fs::path> file;
  if (!out.is_none()) file = fs::path(py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>());
  TrimRequest request;
  std::vector<std::string> target_points;
  for (const auto& [name, values] : targets) {
    target_points.push_back(name);
    request.targets.push_back(values);
  }
  for (auto [name, values] : fixed) {
    std::replace(name.begin(), name.end(), '/', '.');
    request.fixed.emplace_back(name, values);
  }
  TrimResult result;
  Json op_point;
  std::vector<std::string> states, inputs;
  {
    py::gil_scoped_release nogil;
    PointModel model(*d.model, *d.registry, options, free, target_points, point);
    result = trim(model, request);
    op_point = operating_point_json(model, result);
    states = model.state_names();
    inputs = model.input_names();
    if (file) write_text_file(*file, op_point.dump(2) + "\n", "the operating point");
  }
  py::dict r;
  r["converged"] = result.converged;
  r["x"] = numpy_vector(result.x);
  r["u"] = numpy_vector(result.u);
  r["states"] = states;
  r["inputs"] = inputs;
  r["largest_derivative"] = result.largest_derivative;
  r["largest_target_error"] = result.largest_target_error;
  r["unknowns"] = result.unknowns;
  r["equations"] = result.equations;
  r["method"] = result.method;
  r["remaining"] = result.remaining;
  r["op"] = py::module_::import("json").attr("loads")(op_point.dump());
  if (!result.converged)  // as the command's exit 1, the result with it
    raise(run_error("trim did not reach |x'| and target errors below " + number_text(kTrimTolerance) +
                    "; the equations left: " + join(result.remaining)),
          r);
  return r;
}

// For benchmarks/python_bench.py: the seconds per run of the same work in C++ alone (compile and
// Simulator::run with the logs in memory; with `load`, loading too), `runs` times, no Python in
// the loop. Not part of the API.
double cpp_seconds_per_run(const std::string& path, const py::object& set, const py::object& t_final, int runs, bool load) {
  const CompileOptions options = compile_options(set, t_final, py::none());
  py::gil_scoped_release nogil;
  const std::shared_ptr<const Registry> reg = registry();
  std::shared_ptr<const Diagram> model = load_diagram(path, *reg);
  RunOptions run;
  run.keep_logs_in_memory = true;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) {
    if (load) model = load_diagram(path, *reg);
    Simulator sim(compile(*model, *reg, options));
    sim.run(run);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / runs;
}

}  // namespace

PYBIND11_MODULE(_blockrun, m) {
  m.doc() = "blockrun's engine (docs/python.md); import blockrun, not this module";
  m.attr("__version__") = BLOCKRUN_VERSION;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object exception = exception_for(e);
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exception.ptr())), exception.ptr());
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory");
    } catch (const std::exception& e) {  // a folder that cannot be made: in words, as blockrun says it
      PyErr_SetString(PyExc_RuntimeError, exception_text(e).c_str());
    }
  });
  m.def("_set_error_types", [](py::object diagram_error, py::object run_error) {
    diagram_error_type = diagram_error.release().ptr();  // kept for the life of the process
    run_error_type = run_error.release().ptr();
  });

  py::class_<PyLog>(m, "Log", "One sink's log: t, the values (the CSV's columns after t) and their labels.")
      .def_property_readonly("name", [](const PyLog& l) { return l.log->name(); })
      .def_property_readonly("labels", [](const PyLog& l) { return l.log->labels(); })
      .def_property_readonly("t", [](const PyLog& l) { return l.view(true); }, "float64 (N,), read-only, no copy")
      .def_property_readonly("values", [](const PyLog& l) { return l.view(false); }, "float64 (N, m), read-only, no copy")
      .def("__len__", [](const PyLog& l) { return l.log->rows(); })
      .def("__repr__", [](const PyLog& l) {
        return "<blockrun.Log '" + l.log->name() + "': " + std::to_string(l.log->rows()) + " rows: t, " + join(l.log->labels()) + ">";
      });

  py::class_<PyResult>(m, "Result", "A run's logs by sink (dotted path) and how the run went.")
      .def("__getitem__", &PyResult::get)
      .def("__contains__", [](const PyResult& r, const std::string& name) { return r.book->find(name) != nullptr; })
      .def("__iter__", [](const PyResult& r) { return py::iter(py::cast(r.book->names())); })
      .def("__len__", [](const PyResult& r) { return r.book->names().size(); })
      .def("keys", [](const PyResult& r) { return r.book->names(); })
      .def_property_readonly("logs", [](const PyResult& r) {
        py::dict logs;
        for (const std::string& name : r.book->names()) logs[py::str(name)] = py::cast(r.get(name));
        return logs;
      })
      .def_property_readonly("events", [](const PyResult& r) { return events_of(r.run); })
      .def_property_readonly("completed", [](const PyResult& r) { return r.run.completed; })
      .def_property_readonly("steps_run", [](const PyResult& r) { return r.run.steps_run; })
      .def_property_readonly("seconds", [](const PyResult& r) { return r.run.seconds; }, "wall time of the step loop")
      .def_property_readonly("files", [](const PyResult& r) {
        std::vector<std::string> files;
        for (const auto& f : r.run.files) files.push_back(f.string());
        return files;
      })
      .def_property_readonly("warnings", [](const PyResult& r) { return r.run.warnings; })
      .def("__repr__", [](const PyResult& r) {
        return "<blockrun.Result of '" + r.diagram + "': " + std::to_string(r.run.steps_run) + " steps, logs " + join(r.book->names()) + ">";
      });

  py::class_<PySimulation, std::shared_ptr<PySimulation>>(m, "Simulation", "A compiled diagram: run() again without compiling, or step it with advance_to(t).")
      .def("run", &run_simulation, py::kw_only(), py::arg("set") = py::none(),
           "a fresh run from the initial states (set=: new parameter values first, as set() takes them)")
      .def("set", [](PySimulation& s, const py::object& values, const py::kwargs& named) {
             py::dict all;
             if (!values.is_none()) all = py::dict(values);
             for (const auto& [name, value] : named) all[name] = value;
             set_simulation(s, all);
           }, py::arg("values") = py::none(), py::pos_only(),
           "new values for the diagram's parameters, kept for the next runs, without compiling again: set(K=500) or "
           "set({\"K\": 500}); refused (DiagramError) when one changes a signal's size")
      .def_property_readonly("parameters", [](const PySimulation& s) {
             py::dict values;
             const py::object loads = py::module_::import("json").attr("loads");
             for (const auto& [name, value] : s.compiled.overrides) values[py::str(name)] = loads(value.dump());
             return values;
           }, "the values set (compile's set= and set() since), by name; the others are the diagram's own")
      .def("advance_to", &advance_simulation, py::arg("t"), "run the grid up to t, keeping the state")
      .def("end", &end_simulation, "end the run advance_to started: its Result")
      .def_property_readonly("time", [](const PySimulation& s) { return s.time; })
      .def("signal", &signal_value, py::arg("name"), "an output's current value: signal(\"block.port\")")
      .def_property_readonly("t_start", [](const PySimulation& s) { return s.simulator->program().t_start(); })
      .def_property_readonly("t_final", [](const PySimulation& s) { return s.simulator->program().t_final(); })
      .def_property_readonly("dt", [](const PySimulation& s) { return s.simulator->program().dt(); })
      .def_property_readonly("execution_order", [](const PySimulation& s) { return s.simulator->program().execution_order(); });

  py::class_<PyDiagram>(m, "Diagram", "A loaded diagram: run() it, or compile() it once to run it many times.")
      .def_property_readonly("name", [](const PyDiagram& d) { return d.model->name; })
      .def("compile", &compile_diagram, py::kw_only(), py::arg("set") = py::none(), py::arg("t_final") = py::none(),
           py::arg("seed") = py::none(), py::arg("out") = py::none(), py::arg("op") = py::none())
      .def("run", [](const PyDiagram& d, const py::object& set, const py::object& t_final, const py::object& seed, const py::object& out,
                     const py::object& op) { return run_simulation(*compile_diagram(d, set, t_final, seed, out, op), py::none()); },
           py::kw_only(), py::arg("set") = py::none(), py::arg("t_final") = py::none(), py::arg("seed") = py::none(),
           py::arg("out") = py::none(), py::arg("op") = py::none())
      .def("__repr__", [](const PyDiagram& d) { return "<blockrun.Diagram '" + d.model->name + "'>"; });

  m.def("load", &load_file, py::arg("path"));
  m.def("_load_text", &load_text, py::arg("text"), py::arg("file"));
  m.def("blocks", [] { return registry()->types(); }, "the block types, the library's and those registered");
  m.def("describe", [](const std::string& type) { return describe_block(registry()->get(type)); }, py::arg("type"));
  m.def("_schema_text", [] { return diagram_schema(*registry()).dump(); });
  m.def("_linearize", &linearize_diagram, py::arg("diagram"), py::arg("inputs"), py::arg("outputs"), py::arg("op"), py::arg("at"),
        py::arg("set"));
  m.def("_trim", &trim_diagram, py::arg("diagram"), py::arg("free"), py::arg("targets"), py::arg("fixed"), py::arg("op"),
        py::arg("at"), py::arg("set"), py::arg("out"));
  m.def("_sweep_rows", &sweep_rows, py::arg("path"), py::arg("jobs"), py::arg("out"));
  m.def("_register", [](std::string name, py::object cls, std::string doc, std::vector<python::PortSpec> inputs,
                        std::vector<python::PortSpec> outputs, std::vector<std::pair<std::string, py::object>> parameters,
                        std::vector<double> states, std::vector<double> discrete_states, std::vector<std::string> feedthrough) {
    register_type({std::move(name), std::move(doc), std::move(cls), std::move(inputs), std::move(outputs), std::move(parameters),
                   std::move(states), std::move(discrete_states), std::move(feedthrough)});
  });
  m.def("_cpp_seconds_per_run", &cpp_seconds_per_run, py::arg("path"), py::arg("set"), py::arg("t_final"), py::arg("runs"),
        py::arg("load"));
}
