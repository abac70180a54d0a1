#include "engine/analysis/linearize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/compile/program.hpp"

namespace blockrun {

namespace {

std::string dotted(std::string path) {
  std::replace(path.begin(), path.end(), '/', '.');
  return path;
}

std::string element_name(const std::string& base, int i) { return base + "[" + std::to_string(i + 1) + "]"; }

// Linearize and trim take continuous models (docs/diagram-format.md#linearization-and-trim): a
// block with discrete state is refused, with a block of each kind when the diagram mixes them.
void refuse_discrete_states(const Program& program) {
  const ProgramBlock* continuous = nullptr;
  const ProgramBlock* discrete = nullptr;
  for (const ProgramBlock& b : program.blocks()) {
    if (b.state_size > 0 && !continuous) continuous = &b;
    if (b.block->has_state() && !b.continuous_rate && b.state_size == 0 && !discrete) discrete = &b;
  }
  if (!discrete) return;
  const std::string d = "'" + dotted(discrete->path) + "' (" + discrete->type + ")";
  if (continuous)
    throw Error("the diagram mixes continuous states ('" + dotted(continuous->path) + "' (" + continuous->type +
                    ")) and discrete states (" + d + "): a linear model is either continuous or discrete",
                discrete->where(), "linearize the continuous part alone, or make the whole diagram discrete");
  throw Error("the diagram has discrete states (" + d + "), and only continuous models are linearized and trimmed so far",
              discrete->where(), "linearize a diagram whose states are all continuous");
}

}  // namespace

PointModel::PointModel(const Diagram& diagram, const Registry& registry, CompileOptions options,
                       const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                       const OperatingPointChoice& point) {
  options.input_points.insert(options.input_points.end(), inputs.begin(), inputs.end());
  Program program = compile(diagram, registry, options);
  refuse_discrete_states(program);
  for (const std::string& text : inputs) {
    input_points_.push_back(find_signal_point(program, text, "--input"));
    input_blocks_.push_back(find_input_point(program, input_points_.back()));
  }
  for (const std::string& text : outputs) {
    output_points_.push_back(find_signal_point(program, text, "--output"));
    const ProgramBlock* b = program.find(output_points_.back().block);
    const int port = output_points_.back().port;
    output_signals_.emplace_back(BlockAccess::output_data(*b->block, port), BlockAccess::output_elements(*b->block, port));
    output_sizes_total_ += static_cast<std::size_t>(output_signals_.back().second);
    for (int i = 0; i < output_signals_.back().second; ++i) output_names_.push_back(element_name(output_points_.back().name, i));
  }
  for (const ProgramBlock& b : program.blocks())
    for (int i = 0; i < b.state_size; ++i) {
      state_names_.push_back(element_name(dotted(b.path), i));
      state_owners_.emplace_back(dotted(b.path), i);
    }
  simulator_ = std::make_unique<Simulator>(std::move(program));
  Simulator& sim = *simulator_;
  const Program& p = sim.program();
  sim.begin();
  if (point.set) {
    point.set(sim);
  } else if (point.at) {
    const double at = *point.at;
    const double steps = (at - p.t_start()) / p.dt();
    const long k = std::lround(steps);
    if (!(k >= 0 && k <= p.steps()) || std::abs(p.time(k) - at) > 1e-9 * std::max(1.0, std::abs(at))) {
      Where w;
      w.field = "--at";
      throw Error("--at " + number_text(at) + " is not a grid time of the run (t = " + number_text(p.t_start()) + ", " +
                      number_text(p.t_start() + p.dt()) + ", ... " + number_text(p.t_final()) + ")",
                  w, "give t_start + k*dt for a k from 0 to " + std::to_string(p.steps()));
    }
    k_ = k;
    if (k > 0 && !sim.advance_to(k - 1)) {
      RunResult r = sim.end();
      if (r.failure) throw *r.failure;
      throw run_error("the run to the operating point t = " + number_text(at) + " was stopped");
    }
  }
  t_ = p.time(k_);
  const std::vector<double>& x = simulator_->program().continuous_state();
  x0_ = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  std::vector<double> u;
  for (std::size_t j = 0; j < input_blocks_.size(); ++j) {
    const std::vector<double>& du = input_blocks_[j]->du();
    u.insert(u.end(), du.begin(), du.end());
    for (std::size_t i = 0; i < du.size(); ++i) input_names_.push_back(element_name(input_points_[j].name, static_cast<int>(i)));
  }
  u0_ = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
}

PointModel::~PointModel() {
  if (simulator_ && simulator_->running()) {
    try {
      simulator_->end();
    } catch (...) {  // nothing written without an out dir: nothing to report
    }
  }
}

void PointModel::evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& xdot, Eigen::VectorXd& y) {
  const auto set_inputs = [this](const double* values) {
    for (InputPoint* b : input_blocks_) {
      std::copy(values, values + b->du().size(), b->du().begin());
      values += b->du().size();
    }
  };
  xdot.resize(state_count());
  y.resize(output_count());
  set_inputs(u.data());
  try {
    simulator_->evaluate(k_, x.data(), xdot.data(), [&] {
      double* out = y.data();
      for (const auto& [data, count] : output_signals_) out = std::copy(data, data + count, out);
    });
  } catch (...) {
    set_inputs(u0_.data());
    throw;
  }
  set_inputs(u0_.data());
}

LinearModel linearize(PointModel& model) {
  const int n = model.state_count(), m = model.input_count(), p = model.output_count();
  Eigen::VectorXd v(n + m);
  v << model.x0(), model.u0();
  Eigen::MatrixXd F(n, n + m), G(p, n + m);
  Eigen::VectorXd xdot_plus, y_plus, xdot_minus, y_minus;
  const double root = std::cbrt(std::numeric_limits<double>::epsilon());
  for (int j = 0; j < n + m; ++j) {
    const double h = root * std::max(1.0, std::abs(v(j)));
    Eigen::VectorXd plus = v, minus = v;
    plus(j) += h;
    minus(j) -= h;
    const double width = plus(j) - minus(j);  // the step as the doubles hold it
    model.evaluate(plus.head(n), plus.tail(m), xdot_plus, y_plus);
    model.evaluate(minus.head(n), minus.tail(m), xdot_minus, y_minus);
    F.col(j) = (xdot_plus - xdot_minus) / width;
    G.col(j) = (y_plus - y_minus) / width;
  }
  LinearModel result;
  result.A = F.leftCols(n);
  result.B = F.rightCols(m);
  result.C = G.leftCols(n);
  result.D = G.rightCols(m);
  result.t = model.t();
  result.states = model.state_names();
  result.inputs = model.input_names();
  result.outputs = model.output_names();
  return result;
}

namespace {

Json rows_of(const Eigen::MatrixXd& M) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

Json linear_model_json(const LinearModel& model) {
  Json j;
  j["A"] = rows_of(model.A);
  j["B"] = rows_of(model.B);
  j["C"] = rows_of(model.C);
  j["D"] = rows_of(model.D);
  j["sample_time"] = model.sample_time;
  j["states"] = model.states;
  j["inputs"] = model.inputs;
  j["outputs"] = model.outputs;
  j["t"] = model.t;
  return j;
}

}  // namespace blockrun
