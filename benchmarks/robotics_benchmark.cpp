// Robotics benchmarks (issue 3):
//  (a) the SCARA Part 1 diagram (diagrams/scara/jacobian_inverse.json) per step, compiled once and
//      run by the Simulator with logs in memory, against a hand-written loop of the same math with
//      fixed-size Eigen (the same trajectory table with linear interpolation, the same DH chain,
//      Jacobian from the frames, a 4x4 LU solve, forward Euler, the same three logs);
//  (b) the Jacobian-inverse against the Jacobian-transpose diagram per step.
// Per-step figures: the counter "ns_per_step" (the Simulator's step loop only, not compiling or
// opening the logs: manual time from RunResult::seconds).
//
//   build-rob/benchmarks/robotics_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/model/kinematics.hpp"
#include "engine/model.hpp"
#include "engine/program.hpp"
#include "engine/simulator.hpp"

namespace {

std::string source(const std::string& relative) { return std::string(BLOCKRUN_SOURCE_DIR) + "/" + relative; }

const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

void run_diagram(benchmark::State& state, const std::string& relative) {
  const auto model = blockrun::load_diagram(source(relative), registry());
  blockrun::Simulator sim(blockrun::compile(*model, registry()));
  const long steps = sim.program().steps() + 1;
  for (auto _ : state) {
    const blockrun::RunResult result = sim.run();
    if (!result.completed) state.SkipWithError("the run failed");
    state.SetIterationTime(result.seconds);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void BM_ScaraInverseDiagram(benchmark::State& state) { run_diagram(state, "diagrams/scara/jacobian_inverse.json"); }
void BM_ScaraTransposeDiagram(benchmark::State& state) { run_diagram(state, "diagrams/scara/jacobian_transpose.json"); }
void BM_ScaraPseudoInverseDiagram(benchmark::State& state) {
  run_diagram(state, "diagrams/scara/pseudo_inverse_wrist_high.json");
}

// ---- the hand-written loop ---------------------------------------------------------------------

struct Table {  // t, x, y, z, phi, xdot, ydot, zdot, phidot
  std::vector<double> t;
  std::vector<Eigen::Matrix<double, 8, 1>> rows;
};

Table read_circle() {
  std::ifstream file(source("diagrams/scara/data/circle.csv"));
  std::string line;
  std::getline(file, line);
  Table table;
  while (std::getline(file, line)) {
    std::stringstream s(line);
    std::string cell;
    std::getline(s, cell, ',');
    table.t.push_back(std::stod(cell));
    Eigen::Matrix<double, 8, 1> row;
    for (int c = 0; c < 8; ++c) {
      std::getline(s, cell, ',');
      row(c) = std::stod(cell);
    }
    table.rows.push_back(row);
  }
  return table;
}

// A standard DH joint transform with fixed-size Eigen, as the library computes it.
Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d A;
  A.matrix() << ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return A;
}

void BM_ScaraInverseHandWritten(benchmark::State& state) {
  const Table table = read_circle();
  const double dt = 0.001, K = 1000;
  const long n = 5000;
  const Eigen::Vector4d q0(0.95170261203685502, -0.94610728878163164, 0.6, -0.0055953232552233834);
  std::vector<double> log_q((n + 1) * 4), log_x((n + 1) * 4), log_e((n + 1) * 4);
  double checksum = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    Eigen::Vector4d q = q0;
    std::size_t cursor = 0;
    for (long k = 0; k <= n; ++k) {
      const double t = k * dt;
      // xd, xd_dot: linear interpolation in the table, a cursor that moves forward.
      while (cursor + 2 < table.t.size() && table.t[cursor + 1] <= t) ++cursor;
      const double s = std::clamp((t - table.t[cursor]) / (table.t[cursor + 1] - table.t[cursor]), 0.0, 1.0);
      const Eigen::Matrix<double, 8, 1> ref = table.rows[cursor] + s * (table.rows[cursor + 1] - table.rows[cursor]);
      // The DH chain: base, 4 joints (frames 0..4).
      Eigen::Isometry3d frames[5];
      frames[0] = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1));
      frames[1] = frames[0] * dh(q(0), 0, 0.5, 0);
      frames[2] = frames[1] * dh(q(1), 0, 0.5, 0);
      frames[3] = frames[2] * dh(0, -q(2), 0, 0);
      frames[4] = frames[3] * dh(q(3), 0, 0, 0);
      const Eigen::Vector3d p = frames[4].translation();
      const Eigen::Vector4d x(p.x(), p.y(), p.z(), q(0) + q(1) + q(3));
      // J from the frames: revolute [z x (p - o); z], prismatic (scale -1) [-z; 0]; rows x y z wz.
      Eigen::Matrix4d J;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d z = frames[i].linear().col(2);
        Eigen::Vector3d v;
        double wz;
        if (i == 2) {
          v = -z;
          wz = 0;
        } else {
          v = z.cross(p - frames[i].translation());
          wz = z.z();
        }
        J.col(i) << v, wz;
      }
      const Eigen::Vector4d e = ref.head<4>() - x;
      const Eigen::Vector4d v = ref.tail<4>() + K * e;
      const Eigen::Vector4d qdot = J.partialPivLu().solve(v);
      Eigen::Vector4d::Map(&log_q[4 * k]) = q;
      Eigen::Vector4d::Map(&log_x[4 * k]) = x;
      Eigen::Vector4d::Map(&log_e[4 * k]) = e;
      if (k < n) q += dt * qdot;
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    checksum += log_e[4 * n];
    benchmark::DoNotOptimize(checksum);
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = static_cast<double>(n + 1);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(n + 1) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  state.counters["final_error"] = std::abs(log_e[4 * n]) + std::abs(log_e[4 * n + 1]);
}

// ---- the robotics library's pieces, one call each (for the breakdown) --------------------------

void BM_KinematicsUpdateScara(benchmark::State& state) {
  blockrun::robot::Kinematics kin(blockrun::robot::robot_from_file(source("diagrams/robots/scara.json"), "scara"),
                                  blockrun::robot::task_from_names({"x", "y", "z", "phi"}));
  Eigen::Vector4d q(0.9, -0.9, 0.6, 0.1);
  Eigen::Vector4d x;
  Eigen::Matrix4d J;
  for (auto _ : state) {
    q(0) += 1e-9;
    kin.update(q);
    kin.task(x);
    kin.jacobian(J);
    benchmark::DoNotOptimize(J.data());
  }
}

void BM_JacobianInverseSvd4x4(benchmark::State& state) {
  blockrun::robot::JacobianInverse inv(4, 4);
  Eigen::Matrix4d J = Eigen::Matrix4d::Random() + 2 * Eigen::Matrix4d::Identity(), Jinv;
  for (auto _ : state) {
    J(0, 0) += 1e-12;
    inv.compute(J, Jinv);
    benchmark::DoNotOptimize(Jinv.data());
  }
}

}  // namespace

BENCHMARK(BM_ScaraInverseDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraInverseHandWritten)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraTransposeDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraPseudoInverseDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinematicsUpdateScara);
BENCHMARK(BM_JacobianInverseSvd4x4);

BENCHMARK_MAIN();
