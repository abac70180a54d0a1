#include "engine/analysis/linearize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/compile/program.hpp"
#include "engine/run/op_file.hpp"

namespace blockrun {

namespace {

std::string dotted(std::string path) {
  std::replace(path.begin(), path.end(), '/', '.');
  return path;
}

std::string element_name(const std::string& base, int i) { return base + "[" + std::to_string(i + 1) + "]"; }

std::string named(const ProgramBlock& b) { return "'" + dotted(b.path) + "' (" + b.type + ")"; }

// "every 0.05 s", "every 0.05 s from 0.01 s" (a block's hits).
std::string sample_text(const Program& program, const ProgramBlock& b) {
  std::string text = "every " + number_text(b.block->period()) + " s";
  if (b.offset_steps != 0) text += " from " + number_text(program.time(b.offset_steps) - program.t_start()) + " s";
  return text;
}

// Whether a block keeps a sampled value between steps (a discrete state, a held sample) or holds
// its output over a sample time of its own.
bool sampled(const ProgramBlock& b) {
  return !b.continuous_rate && b.state_size == 0 && (b.block->has_state() || b.period_steps != 1);
}

// A linear model is either continuous or discrete of one period
// (docs/diagram-format.md#linearization-and-trim): a diagram that mixes continuous and discrete
// states is refused naming a block of each kind, one whose discrete blocks hit at different
// times naming two of them. The first discrete block with state, or null.
const ProgramBlock* discrete_kind(const Program& program) {
  const ProgramBlock* continuous = nullptr;
  const ProgramBlock* discrete = nullptr;
  for (const ProgramBlock& b : program.blocks()) {
    if (b.state_size > 0 && !continuous) continuous = &b;
    if (b.block->has_state() && !b.continuous_rate && b.state_size == 0 && !discrete) discrete = &b;
  }
  if (!discrete) return nullptr;
  if (continuous)
    throw Error("the diagram mixes continuous states (" + named(*continuous) + ") and discrete states (" + named(*discrete) +
                    "): a linear model is either continuous or discrete",
                discrete->where(), "linearize the continuous part alone, or make the whole diagram discrete");
  for (const ProgramBlock& b : program.blocks())
    if (sampled(b) && (b.period_steps != discrete->period_steps || b.offset_steps != discrete->offset_steps))
      throw Error("the diagram's discrete blocks have different sample times: " + named(*discrete) + " " +
                      sample_text(program, *discrete) + " and " + named(b) + " " + sample_text(program, b) +
                      ", and a discrete linear model has one",
                  b.where(), "give every discrete block the same sample_time (or none, for dt)");
  return discrete;
}

}  // namespace

PointModel::PointModel(const Diagram& diagram, const Registry& registry, CompileOptions options,
                       const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                       const OperatingPointChoice& point) {
  if (point.at && point.op_file) {
    Where w;
    w.field = "--op";
    throw Error("both --at and --op give the operating point", w, "give one: --at T or --op FILE");
  }
  // An operating point's inputs are input points too, held at the file's values
  // (docs/diagram-format.md#operating-points).
  std::vector<OpInput> op_inputs;
  if (point.op_file) {
    op_inputs = read_op_inputs(*point.op_file);
    add_op_input_points(options, op_inputs);
  }
  options.input_points.insert(options.input_points.end(), inputs.begin(), inputs.end());
  Program program = compile(diagram, registry, options);
  const ProgramBlock* discrete = discrete_kind(program);
  apply_op_inputs(program, op_inputs);
  for (const std::string& text : inputs) {
    input_points_.push_back(find_signal_point(program, text, "--input"));
    input_blocks_.push_back(find_input_point(program, input_points_.back()));
  }
  for (const OpInput& held : op_inputs) {
    const SignalPoint p = find_signal_point(program, held.point, held.where);
    const bool given = std::any_of(input_points_.begin(), input_points_.end(), [&](const SignalPoint& q) { return q.name == p.name; });
    if (!given) held_inputs_.emplace_back(p.name, held.values);
  }
  for (const std::string& text : outputs) {
    output_points_.push_back(find_signal_point(program, text, "--output"));
    const ProgramBlock* b = program.find(output_points_.back().block);
    const int port = output_points_.back().port;
    output_signals_.emplace_back(BlockAccess::output_data(*b->block, port), BlockAccess::output_elements(*b->block, port));
    output_sizes_total_ += static_cast<std::size_t>(output_signals_.back().second);
    for (int i = 0; i < output_signals_.back().second; ++i) output_names_.push_back(element_name(output_points_.back().name, i));
  }
  const auto& blocks = program.blocks();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const ProgramBlock& pb = blocks[b];
    const bool discrete_state = discrete && pb.block->has_state() && !pb.continuous_rate && pb.state_size == 0;
    const int size = discrete_state ? pb.block->discrete_state_size() : pb.state_size;
    if (discrete_state && size > 0) discrete_blocks_.push_back(static_cast<int>(b));
    for (int i = 0; i < size; ++i) {
      state_names_.push_back(element_name(dotted(pb.path), i));
      state_owners_.emplace_back(dotted(pb.path), i);
    }
  }
  long period = 1, offset = 0;
  const std::size_t first_discrete = discrete ? static_cast<std::size_t>(discrete - blocks.data()) : 0;
  if (discrete) {
    sample_time_ = discrete->block->period();
    period = discrete->period_steps;
    offset = discrete->offset_steps;
  }
  simulator_ = std::make_unique<Simulator>(std::move(program));
  Simulator& sim = *simulator_;
  const Program& p = sim.program();
  Where at_where;
  at_where.field = "--at";
  if (point.op_file) {
    RunOptions from_file;
    from_file.start = read_op_file(*point.op_file, sim);
    k_ = from_file.start->step;
    at_where = Where::in_file(*point.op_file);
    sim.begin(from_file);
  } else {
    sim.begin();
  }
  if (point.set) {
    point.set(sim);
  } else if (point.at) {
    const double at = *point.at;
    const double steps = (at - p.t_start()) / p.dt();
    const long k = std::lround(steps);
    if (!(k >= 0 && k <= p.steps()) || std::abs(p.time(k) - at) > 1e-9 * std::max(1.0, std::abs(at)))
      throw Error("--at " + number_text(at) + " is not a grid time of the run (t = " + number_text(p.t_start()) + ", " +
                      number_text(p.t_start() + p.dt()) + ", ... " + number_text(p.t_final()) + ")",
                  at_where, "give t_start + k*dt for a k from 0 to " + std::to_string(p.steps()));
    k_ = k;
    if (k > 0 && !sim.advance_to(k - 1)) {
      RunResult r = sim.end();
      if (r.failure) throw *r.failure;
      throw run_error("the run to the operating point t = " + number_text(at) + " was stopped");
    }
  }
  t_ = p.time(k_);
  // A discrete model runs one period from a hit of its blocks (before their first hit the states
  // are still the initial ones, as at it).
  if (discrete && k_ > offset && (k_ - offset) % period != 0)
    throw Error("the operating point t = " + number_text(t_) + " is not a sample hit of the discrete states (" +
                    named(p.blocks()[first_discrete]) + " " + sample_text(p, p.blocks()[first_discrete]) + ")",
                at_where, "take a time where they hit: t = " + number_text(p.time(k_ - (k_ - offset) % period)) + " or " +
                              number_text(p.time(k_ - (k_ - offset) % period + period)));
  std::vector<double> x;
  if (discrete) {
    for (int b : discrete_blocks_) {
      const Block& block = *p.blocks()[static_cast<std::size_t>(b)].block;
      x.resize(x.size() + static_cast<std::size_t>(block.discrete_state_size()));
      block.save_state(x.data() + x.size() - block.discrete_state_size());
    }
  } else {
    x = p.continuous_state();
  }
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
    const auto measure = [&] {
      double* out = y.data();
      for (const auto& [data, count] : output_signals_) out = std::copy(data, data + count, out);
    };
    if (discrete()) simulator_->evaluate_discrete(k_, discrete_blocks_, x.data(), xdot.data(), measure);
    else simulator_->evaluate(k_, x.data(), xdot.data(), measure);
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
  result.sample_time = model.sample_time();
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
