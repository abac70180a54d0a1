#include "tools/cli/control_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/linearize.hpp"
#include "engine/analysis/trim.hpp"
#include "engine/expression.hpp"
#include "engine/io/matfile.hpp"
#include "engine/io/text_file.hpp"
#include "engine/load/diagram.hpp"
#include "tools/cli/terminal_text.hpp"

namespace fs = std::filesystem;

namespace blockrun::cli {

namespace {

const char* const kLinearizeHelp = R"(usage:
  blockrun linearize DIAGRAM.json --input BLOCK[.PORT]... --output BLOCK[.PORT]... [--op op.json | --at T] [--set NAME=VALUE]... [--out FILE.json|FILE.mat]

The linear model of the diagram around an operating point (docs/diagram-format.md#linearization-and-trim):
continuous states: x' = A x + B u, y = C x + D u; discrete states of one period T:
x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], with "sample_time" T.
  --input BLOCK[.PORT]   an input point: u perturbs the signal leaving BLOCK.PORT (the first output
                         without .PORT) wherever it goes; repeat, or give several after one --input
  --output BLOCK[.PORT]  an output point: y measures the signal leaving BLOCK.PORT
  --at T                 the operating point: the states the run reaches at grid time T
                         (default: the initial states)
  --op FILE              the operating point of an op.json (blockrun --save-op, blockrun trim --out):
                         its t, its states, and its "inputs" added at those signals
  --set NAME=VALUE       a top-level parameter, as for a run
  --out FILE.json        {"A","B","C","D" (rows as arrays), "sample_time", "states", "inputs",
                         "outputs", "t"}; FILE.mat: the variables A, B, C, D, sample_time, t, states,
                         inputs, outputs. Without --out the matrices are printed.
x: the diagram's states in execution order ("<block path>[i]"): all continuous, or all discrete
with one sample time (each block's discrete state as op.json has it); a diagram mixing both, or
discrete blocks of different sample times, is refused. A discrete model starts at a sample hit
and runs one period: every output, then every update. Central differences, steps
eps^(1/3) * max(1, |value|): exact to rounding on linear diagrams; blocks with modes in the mode of
the operating point.
)";

const char* const kTrimHelp = R"(usage:
  blockrun trim DIAGRAM.json [--free BLOCK[.PORT]...] [--target BLOCK[.PORT]=VALUE...] [--fix BLOCK=VALUE...] [--op op.json | --at T] [--set NAME=VALUE]... [--out op.json]

An equilibrium of the diagram (docs/diagram-format.md#linearization-and-trim): the continuous states
and the free inputs' values such that x' = 0 and every target equals its value.
  --free BLOCK[.PORT]          an input point (a value added to that signal) the trim may choose
  --target BLOCK[.PORT]=VALUE  an output that must equal VALUE (a number for every element, or a
                               JSON array)
  --fix BLOCK=VALUE            hold BLOCK's continuous states at VALUE (their x' = 0 stays an equation)
  --at T                       start from the states the run reaches at grid time T (default: the
                               initial states); the free inputs start at 0
  --op FILE                    start from an op.json's t and states; its "inputs" are added at those
                               signals (a free one starts at its value there) and written back
  --out op.json                {"blockrun_op": 1, "t", "states": {"<block path>": [...]},
                               "inputs": {"BLOCK.PORT": [...]}}, which blockrun --op and
                               blockrun linearize --op read
As many unknowns as equations: Newton's method (SUNDIALS KINSOL, line search); more unknowns: the
least-squares solution nearest the start; fewer: refused. Prints the largest |x'| and target
error; exit 1, naming the equations left, when they are not both below 1e-9. Continuous states
only: a diagram with discrete states is refused.
)";

Error usage(const std::string& command, const std::string& message, const std::string& hint = {}) {
  Where w;
  w.field = "command line";
  return Error(message, w, hint.empty() ? "see blockrun " + command + " --help" : hint);
}

// "NAME=VALUE" with VALUE a number or a JSON array of numbers.
std::pair<std::string, std::vector<double>> assignment(const std::string& command, const std::string& flag, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw usage(command, flag + " '" + text + "' is not BLOCK=VALUE", flag + " x=1.5, " + flag + " arm.q=[0.5,0]");
  const std::string value = text.substr(eq + 1);
  std::vector<double> values;
  const Json j = Json::parse(value, nullptr, false);
  if (!j.is_discarded() && j.is_number()) values.push_back(j.get<double>());
  else if (!j.is_discarded() && j.is_array() && !j.empty()) {
    for (const Json& e : j) {
      if (!e.is_number()) throw usage(command, flag + " '" + text + "': '" + value + "' is not a number or an array of numbers");
      values.push_back(e.get<double>());
    }
  } else {
    try {
      values.push_back(evaluate_expression(value));
    } catch (const Error&) {
      throw usage(command, flag + " '" + text + "': '" + value + "' is not a number or an array of numbers",
                  flag + " x=1.5, " + flag + " arm.q=[0.5,0]");
    }
  }
  return {text.substr(0, eq), values};
}

std::string matrix_text(const std::string& name, const Eigen::MatrixXd& M, const std::vector<std::string>& row_names) {
  std::string s = name + " (" + std::to_string(M.rows()) + "x" + std::to_string(M.cols()) + ")" + (M.size() ? ":\n" : "\n");
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    char cell[40];
    s += "  ";
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      std::snprintf(cell, sizeof cell, " %15.8g", M(i, j));
      s += cell;
    }
    if (static_cast<std::size_t>(i) < row_names.size()) s += "   " + row_names[static_cast<std::size_t>(i)];
    s += "\n";
  }
  return s;
}

void write_json(const fs::path& path, const Json& j) { write_text_file(path, j.dump(2) + "\n", "the file"); }

}  // namespace

int run_control_command(int argc, char** argv, const Registry& registry) {
  const std::string command = argv[1];
  const bool linearizing = command == "linearize";
  std::string diagram;
  std::vector<std::string> inputs, outputs, targets_text, fixes_text;
  std::optional<fs::path> out;
  OperatingPointChoice point;
  CompileOptions compile;
  const std::vector<std::string> known = linearizing
      ? std::vector<std::string>{"--input", "--output", "--at", "--op", "--set", "--out", "--help"}
      : std::vector<std::string>{"--free", "--target", "--fix", "--at", "--op", "--set", "--out", "--help"};
  std::vector<std::string>* list = nullptr;  // where the words after a repeatable option go
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value_of = [&]() -> std::string {
      if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0) throw usage(command, a + " needs a value");
      return argv[++i];
    };
    const auto repeatable = [&](std::vector<std::string>& into) {
      into.push_back(value_of());
      list = &into;
    };
    if (a == "--help" || a == "-h") {
      std::cout << (linearizing ? kLinearizeHelp : kTrimHelp);
      return kExitOk;
    }
    if (a.rfind("--", 0) != 0 && list) {
      list->push_back(a);
      continue;
    }
    list = nullptr;
    if (linearizing && a == "--input") repeatable(inputs);
    else if (linearizing && a == "--output") repeatable(outputs);
    else if (!linearizing && a == "--free") repeatable(inputs);
    else if (!linearizing && a == "--target") repeatable(targets_text);
    else if (!linearizing && a == "--fix") repeatable(fixes_text);
    else if (a == "--at") {
      const std::string s = value_of();
      try {
        point.at = evaluate_expression(s);
      } catch (const Error& e) {
        throw usage(command, "--at: " + e.message(), "--at T, a grid time of the run");
      }
    } else if (a == "--op") {
      point.op_file = value_of();
    } else if (a == "--set") {
      try {
        compile.set(value_of());
      } catch (const Error& e) {
        throw usage(command, e.message(), e.hint());
      }
    } else if (a == "--out") out = value_of();
    else if (a.rfind("-", 0) == 0) throw usage(command, "unknown option '" + a + "' for blockrun " + command, did_you_mean(a, known));
    else if (diagram.empty()) diagram = a;
    else throw usage(command, "two diagrams given: '" + diagram + "' and '" + a + "'");
  }
  if (diagram.empty()) throw usage(command, "no diagram given");
  if (point.at && point.op_file) throw usage(command, "--at and --op both give the operating point", "give one: --at T or --op FILE");
  if (linearizing && (inputs.empty() || outputs.empty()))
    throw usage(command, std::string("no ") + (inputs.empty() ? "--input" : "--output") + " point given",
                "blockrun linearize DIAGRAM.json --input BLOCK[.PORT] --output BLOCK[.PORT]");
  if (out) {
    const std::string ext = out->extension().string();
    if (ext != ".json" && !(linearizing && ext == ".mat"))
      throw usage(command, "--out '" + out->string() + "': " + (linearizing ? "a .json or .mat file" : "a .json file"));
  }
  const auto model_file = load_diagram(diagram, registry);
  if (linearizing) {
    PointModel model(*model_file, registry, compile, inputs, outputs, point);
    const LinearModel lin = linearize(model);
    if (out && out->extension() == ".mat") {
      matfile::write_variables(*out, {{"A", lin.A}, {"B", lin.B}, {"C", lin.C}, {"D", lin.D},
                                      {"sample_time", Eigen::MatrixXd::Constant(1, 1, lin.sample_time)},
                                      {"t", Eigen::MatrixXd::Constant(1, 1, lin.t)}},
                               {{"states", lin.states}, {"inputs", lin.inputs}, {"outputs", lin.outputs}});
    } else if (out) {
      write_json(*out, linear_model_json(lin));
    }
    if (out) {
      std::cout << "wrote " << out->string() << " (" << lin.states.size() << " states, " << lin.inputs.size() << " inputs, "
                << lin.outputs.size() << " outputs, t = " << number_text(lin.t) << ")\n";
      return kExitOk;
    }
    std::cout << "linear model at t = " << number_text(lin.t)
              << (lin.sample_time > 0 ? " (discrete, sample time " + number_text(lin.sample_time) +
                                            ": x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k])\n"
                                      : std::string(" (continuous: x' = A x + B u, y = C x + D u)\n"))
              << "states: " << terminal_text(join(lin.states)) << "\n"
              << "inputs: " << terminal_text(join(lin.inputs)) << "\n"
              << "outputs: " << terminal_text(join(lin.outputs)) << "\n"
              << matrix_text("A", lin.A, lin.states) << matrix_text("B", lin.B, lin.states)
              << matrix_text("C", lin.C, lin.outputs) << matrix_text("D", lin.D, lin.outputs);
    return kExitOk;
  }
  TrimRequest request;
  std::vector<std::string> target_points;
  for (const std::string& t : targets_text) {
    auto [name, values] = assignment(command, "--target", t);
    target_points.push_back(name);
    request.targets.push_back(values);
  }
  for (const std::string& f : fixes_text) {
    auto [name, values] = assignment(command, "--fix", f);
    std::replace(name.begin(), name.end(), '/', '.');
    request.fixed.emplace_back(name, values);
  }
  PointModel model(*model_file, registry, compile, inputs, target_points, point);
  const TrimResult result = trim(model, request);
  std::cout << "trim: " << result.unknowns << " unknowns, " << result.equations << " equations"
            << (result.method.empty() ? "" : ", " + result.method) << "\n"
            << "largest |x'|: " << number_text(result.largest_derivative)
            << ", largest target error: " << number_text(result.largest_target_error) << "\n";
  for (std::size_t i = 0; i < model.state_names().size(); ++i)
    std::cout << "  " << terminal_text(model.state_names()[i]) << " = " << number_text(result.x(static_cast<Eigen::Index>(i))) << "\n";
  for (std::size_t i = 0; i < model.input_names().size(); ++i)
    std::cout << "  " << terminal_text(model.input_names()[i]) << " += " << number_text(result.u(static_cast<Eigen::Index>(i))) << "\n";
  if (out) {
    write_json(*out, operating_point_json(model, result));
    std::cout << "wrote " << out->string() << "\n";
  }
  if (!result.converged) {
    std::cerr << "blockrun: run failed: trim did not reach |x'| and target errors below " << number_text(kTrimTolerance)
              << "; the equations left: " << terminal_text(join(result.remaining)) << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace blockrun::cli
