// Runs the shipped robotics diagrams through the library API (load, compile, Simulator) and hands
// their logs over as matrices.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/simulator.hpp"

namespace robotics_diagrams {

using blockrun::Json;

inline const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

inline std::string source_path(const std::string& relative) { return std::string(BLOCKRUN_SOURCE_DIR) + "/" + relative; }

inline blockrun::robot::Robot load_robot(const std::string& name) {
  return blockrun::robot::robot_from_file(source_path("diagrams/robots/" + name + ".json"), name);
}

struct DiagramRun {
  std::unique_ptr<blockrun::Simulator> sim;
  blockrun::RunResult result;
  Eigen::MatrixXd log(const std::string& name) const { return sim->log(name); }
  double dt() const { return sim->program().dt(); }
};

// Runs diagrams/<relative> with `--set` overrides, logs in memory.
inline DiagramRun run_diagram(const std::string& relative, std::vector<std::pair<std::string, Json>> overrides = {}) {
  const auto model = blockrun::load_diagram(source_path("diagrams/" + relative), registry());
  blockrun::CompileOptions options;
  options.overrides = std::move(overrides);
  DiagramRun run;
  run.sim = std::make_unique<blockrun::Simulator>(blockrun::compile(*model, registry(), options));
  run.result = run.sim->run();
  return run;
}

// max over rows with t >= t_from of the Euclidean norm of the values (columns 1..).
inline double max_norm_after(const Eigen::MatrixXd& log, double t_from) {
  double worst = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r)
    if (log(r, 0) >= t_from - 1e-12) worst = std::max(worst, log.row(r).tail(log.cols() - 1).norm());
  return worst;
}

inline double rms_after(const Eigen::MatrixXd& log, double t_from) {
  double sum = 0;
  long count = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r)
    if (log(r, 0) >= t_from - 1e-12) {
      sum += log.row(r).tail(log.cols() - 1).squaredNorm();
      ++count;
    }
  return std::sqrt(sum / static_cast<double>(count));
}

// The smallest distance of any logged joint value to its limits (negative: outside).
inline double limit_margin(const Eigen::MatrixXd& q_log, const blockrun::robot::Robot& robot) {
  double margin = 1e300;
  for (Eigen::Index r = 0; r < q_log.rows(); ++r)
    for (int i = 0; i < robot.dof(); ++i) {
      const double q = q_log(r, 1 + i);
      margin = std::min({margin, q - robot.joints[i].q_min, robot.joints[i].q_max - q});
    }
  return margin;
}

// The mean over the run of sum_i |q_i - qbar_i| / (qmax_i - qmin_i) / n: how far, on average and
// as a fraction of the range, the joints sit from the middle of their ranges.
inline double mean_distance_from_middle(const Eigen::MatrixXd& q_log, const blockrun::robot::Robot& robot) {
  double sum = 0;
  for (Eigen::Index r = 0; r < q_log.rows(); ++r)
    for (int i = 0; i < robot.dof(); ++i) {
      const auto& j = robot.joints[i];
      sum += std::abs(q_log(r, 1 + i) - (j.q_min + j.q_max) / 2) / (j.q_max - j.q_min);
    }
  return sum / static_cast<double>(q_log.rows() * robot.dof());
}

inline double column_mean(const Eigen::MatrixXd& log, int column) { return log.col(column).mean(); }

}  // namespace robotics_diagrams
