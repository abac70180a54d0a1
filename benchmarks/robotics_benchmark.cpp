// Robotics benchmarks (benchmarks/README.md has the figures):
//  (a) the SCARA Part 1 diagram (diagrams/scara/jacobian_inverse.json) per step, compiled once and
//      run by the Simulator with logs in memory, against a hand-written loop of the same math with
//      fixed-size Eigen (the same trajectory table with linear interpolation, the same DH chain,
//      Jacobian from the frames, a 4x4 LU solve, forward Euler, and the diagram's five logs:
//      three ToWorkspace and two Scopes); the hand loop also with the Product block's per-step
//      regularity test ("Checked"), and the diagram without its sinks (the math alone);
//  (b) the Jacobian-inverse against the Jacobian-transpose diagram per step;
//  (c) the UR5 full-pose tracking diagram (diagrams/ur5/pose_tracking.json, a URDF robot) against a
//      hand-written fixed-size loop of the same equations.
// Per-step figures: the counter "ns_per_step" (the Simulator's step loop only, not compiling or
// opening the logs: manual time from RunResult::seconds). This machine's timings drift from one
// repetition to the next, so compare interleaved repetitions:
//
//   build/benchmarks/robotics_benchmark --benchmark_filter=Scara --benchmark_repetitions=15 \
//       --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include "blocks/library.hpp"
#include "blocks/robotics/robot/kinematics.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/log.hpp"
#include "engine/run/simulator.hpp"

namespace {

std::string source(const std::string& relative) { return std::string(BLOCKRUN_SOURCE_DIR) + "/" + relative; }

const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

void run_program(benchmark::State& state, blockrun::Program program) {
  blockrun::Simulator sim(std::move(program));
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

// The same with every log streamed to its CSV file in a temporary folder, as `blockrun --out DIR`
// writes them (the pictures off): the text of each row is part of the step.
void run_program_to_csv(benchmark::State& state, blockrun::Program program) {
  blockrun::Simulator sim(std::move(program));
  const long steps = sim.program().steps() + 1;
  blockrun::RunOptions options;
  options.out_dir = std::filesystem::temp_directory_path() / ("robotics_benchmark_" + std::to_string(::getpid()));
  options.pictures = false;
  for (auto _ : state) {
    const blockrun::RunResult result = sim.run(options);
    if (!result.completed) state.SkipWithError("the run failed");
    state.SetIterationTime(result.seconds);
  }
  std::filesystem::remove_all(*options.out_dir);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void run_diagram(benchmark::State& state, const std::string& relative) {
  const auto model = blockrun::load_diagram(source(relative), registry());
  run_program(state, blockrun::compile(*model, registry()));
}

// The diagram without its sinks (ToWorkspace, Scope, ArmAnimation and the links to them): the
// math alone, for the breakdown of where the time goes.
void run_diagram_without_sinks(benchmark::State& state, const std::string& relative) {
  std::ifstream file(source(relative));
  nlohmann::ordered_json diagram = nlohmann::ordered_json::parse(file);
  std::set<std::string> sinks;
  auto& blocks = diagram["blocks"];
  for (auto it = blocks.begin(); it != blocks.end();) {
    const std::string type = (*it)["type"];
    if (type == "ToWorkspace" || type == "Scope" || type == "ArmAnimation") {
      sinks.insert((*it)["name"].get<std::string>());
      it = blocks.erase(it);
    } else {
      ++it;
    }
  }
  nlohmann::ordered_json links = nlohmann::ordered_json::array();
  for (auto link : diagram["links"]) {
    nlohmann::ordered_json to = nlohmann::ordered_json::array();
    for (const auto& target : link["to"].is_array() ? link["to"] : nlohmann::ordered_json::array({link["to"]})) {
      const std::string name = target.get<std::string>();
      if (!sinks.count(name.substr(0, name.find('.')))) to.push_back(target);
    }
    if (!to.empty()) {
      link["to"] = to;
      links.push_back(link);
    }
  }
  diagram["links"] = links;
  const auto model = blockrun::load_diagram_text(diagram.dump(), source(relative), registry());
  run_program(state, blockrun::compile(*model, registry()));
}

void BM_ScaraInverseDiagram(benchmark::State& state) { run_diagram(state, "diagrams/scara/jacobian_inverse.json"); }
void BM_ScaraInverseDiagramToCsv(benchmark::State& state) {
  const auto model = blockrun::load_diagram(source("diagrams/scara/jacobian_inverse.json"), registry());
  run_program_to_csv(state, blockrun::compile(*model, registry()));
}
void BM_ScaraInverseDiagramWithoutSinks(benchmark::State& state) {
  run_diagram_without_sinks(state, "diagrams/scara/jacobian_inverse.json");
}
void BM_ScaraTransposeDiagram(benchmark::State& state) { run_diagram(state, "diagrams/scara/jacobian_transpose.json"); }
void BM_ScaraPseudoInverseDiagram(benchmark::State& state) {
  run_diagram(state, "diagrams/scara/pseudo_inverse_wrist_high.json");
}

// ---- the hand-written loop ---------------------------------------------------------------------

// A data file's samples: its times, and the N columns after time as one vector a row.
template <int N>
struct Samples {
  std::vector<double> t;
  std::vector<Eigen::Matrix<double, N, 1>> rows;
};

template <int N>
Samples<N> read_samples(const std::string& relative) {
  const Eigen::MatrixXd m = blockrun::read_csv_log(source(relative));
  Samples<N> samples;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    samples.t.push_back(m(i, 0));
    samples.rows.push_back(m.row(i).segment<N>(1).transpose());
  }
  return samples;
}

using Table = Samples<8>;  // t, x, y, z, phi, xdot, ydot, zdot, phidot
Table read_circle() { return read_samples<8>("diagrams/scara/data/circle.csv"); }

// A standard DH joint transform with fixed-size Eigen, as the library computes it.
Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d A;
  A.matrix() << ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return A;
}

// The diagram's five logs, rows of [t, 4 values]: log_q, log_x, log_error and the two Scopes'
// (scope_q, scope_error), which record q and e again.
struct HandLogs {
  explicit HandLogs(long rows) : q(5 * rows), x(5 * rows), e(5 * rows), scope_q(5 * rows), scope_e(5 * rows) {}
  std::vector<double> q, x, e, scope_q, scope_e;
};

void put_row(std::vector<double>& log, long k, double t, const Eigen::Vector4d& v) {
  log[5 * k] = t;
  Eigen::Vector4d::Map(&log[5 * k + 1]) = v;
}

// One run of the hand-written loop: 5 s at dt = 1 ms, the same math as the diagram, logged in
// preallocated buffers. Not inlined, so that a profiler sees one run as one call.
// kCheckRegular: also make the regularity test the Product block makes every step (docs/diagram-format.md#42-math: a
// singular matrix stops the run), rcond = 1 / (||J||_1 ||inv(J)||_1) >= eps, by the block's own
// method (blocks/common/regularity.hpp).
template <bool kCheckRegular>
[[gnu::noinline]] bool run_hand_loop(const Table& table, HandLogs& logs) {
  const double dt = 0.001, K = 1000;
  const long n = 5000;
  Eigen::Vector4d q(0.95170261203685502, -0.94610728878163164, 0.6, -0.0055953232552233834);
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
    const Eigen::PartialPivLU<Eigen::Matrix4d> lu(J);
    const Eigen::Vector4d qdot = lu.solve(v);
    if constexpr (kCheckRegular) {
      // As the block: the Hadamard lower bound of rcond from the LU's pivots, the exact rcond
      // (an LU inverse) only below 1e-6 (the range guards of regularity.hpp left out: the SCARA's
      // J is of order 1).
      const double norm = J.cwiseAbs().colwise().sum().maxCoeff();
      const Eigen::Vector4d squared = J.colwise().squaredNorm();
      const double abs_det = lu.matrixLU().diagonal().cwiseAbs().prod();
      const double bound = abs_det / (4 * norm * std::sqrt(squared.prod() / squared.minCoeff()));
      if (!(bound >= 1e-6)) {
        const double rcond = 1.0 / (norm * Eigen::Matrix4d(lu.inverse()).cwiseAbs().colwise().sum().maxCoeff());
        if (!(rcond >= std::numeric_limits<double>::epsilon())) return false;
      }
    }
    put_row(logs.q, k, t, q);
    put_row(logs.x, k, t, x);
    put_row(logs.e, k, t, e);
    put_row(logs.scope_q, k, t, q);
    put_row(logs.scope_e, k, t, e);
    if (k < n) q += dt * qdot;
  }
  return true;
}

template <bool kCheckRegular>
void hand_written(benchmark::State& state) {
  const Table table = read_circle();
  const long n = 5000;
  HandLogs logs(n + 1);
  double checksum = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    if (!run_hand_loop<kCheckRegular>(table, logs)) state.SkipWithError("J became singular");
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    checksum += logs.e[5 * n + 1];
    benchmark::DoNotOptimize(checksum);
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = static_cast<double>(n + 1);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(n + 1) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  state.counters["final_error"] = std::abs(logs.e[5 * n + 1]) + std::abs(logs.e[5 * n + 2]);
}

void BM_ScaraInverseHandWritten(benchmark::State& state) { hand_written<false>(state); }
void BM_ScaraInverseHandWrittenChecked(benchmark::State& state) { hand_written<true>(state); }

// ---- the UR5 full-pose tracking (diagrams/ur5/pose_tracking.json) against a hand loop ----------

void BM_Ur5PoseTrackingDiagram(benchmark::State& state) { run_diagram(state, "diagrams/ur5/pose_tracking.json"); }

using PathTable = Samples<13>;  // t; x y z qw qx qy qz vx vy vz wx wy wz
PathTable read_path() { return read_samples<13>("diagrams/ur5/data/path.csv"); }

struct Ur5Joints {  // each joint's origin (R, p) and unit axis, read once from the URDF file
  Eigen::Matrix3d R[6];
  Eigen::Vector3d p[6], axis[6];
  Eigen::Isometry3d tool;
};

Ur5Joints read_ur5() {
  const blockrun::robot::Robot robot = blockrun::robot::robot_from_file(source("diagrams/robots/ur5.urdf"), "ur5");
  Ur5Joints j;
  for (int i = 0; i < 6; ++i) {
    j.R[i] = robot.joints[i].origin.linear();
    j.p[i] = robot.joints[i].origin.translation();
    j.axis[i] = robot.joints[i].axis;
  }
  j.tool = robot.tool;
  return j;
}

// The diagram's logs: log_q and log_error ([t, 6 values]) and the two Scopes ([t, 3 values]).
struct Ur5Logs {
  explicit Ur5Logs(long rows) : q(7 * rows), e(7 * rows), scope_p(4 * rows), scope_o(4 * rows) {}
  std::vector<double> q, e, scope_p, scope_o;
};

// One run: 6 s at dt = 1 ms, the diagram's equations with fixed-size Eigen: the path by linear
// interpolation, Td from the normalised quaternion, T = origin_1 Rot(a_1, q_1) ... tool, the
// quaternion pose error, the geometric Jacobian, its pseudo-inverse by a 6x6 SVD, forward Euler.
[[gnu::noinline]] void run_ur5_loop(const PathTable& table, const Ur5Joints& arm, Ur5Logs& logs) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const double dt = 0.001, K = 50;
  const long n = 6000;
  Vector6d q;
  q << 0.3, -1.2, 1.5, -1.9, -1.5707963267948966, 0.2;
  std::size_t cursor = 0;
  Eigen::JacobiSVD<Matrix6d> svd(6, 6, Eigen::ComputeFullU | Eigen::ComputeFullV);
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt;
    while (cursor + 2 < table.t.size() && table.t[cursor + 1] <= t) ++cursor;
    const double s = std::clamp((t - table.t[cursor]) / (table.t[cursor + 1] - table.t[cursor]), 0.0, 1.0);
    const Eigen::Matrix<double, 13, 1> ref = table.rows[cursor] + s * (table.rows[cursor + 1] - table.rows[cursor]);
    Eigen::Quaterniond qd(ref(3), ref(4), ref(5), ref(6));
    qd.normalize();
    // The chain: frame i+1 = frame i * origin_i * Rot(axis_i, q_i); z_i and o_i its axis and origin.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Vector3d z[6], o[6];
    for (int i = 0; i < 6; ++i) {
      p += R * arm.p[i];
      R = R * arm.R[i];
      z[i] = R * arm.axis[i];
      o[i] = p;
      R = R * Eigen::AngleAxisd(q(i), arm.axis[i]).toRotationMatrix();
    }
    const Eigen::Vector3d pe = p + R * arm.tool.translation();
    const Eigen::Matrix3d Re = R * arm.tool.linear();
    // e = [p_d - p; eta eps_d - eta_d eps - eps_d x eps], both quaternions with eta >= 0.
    Eigen::Quaterniond qa(Re);
    if (qa.w() < 0) qa.coeffs() *= -1;
    if (qd.w() < 0) qd.coeffs() *= -1;
    Vector6d e;
    e << ref.head<3>() - pe, qa.w() * qd.vec() - qd.w() * qa.vec() - qd.vec().cross(qa.vec());
    Matrix6d J;
    for (int i = 0; i < 6; ++i) J.col(i) << z[i].cross(pe - o[i]), z[i];
    svd.compute(J);
    const Vector6d sigma = svd.singularValues();
    const double tolerance = 6 * std::numeric_limits<double>::epsilon() * sigma(0);
    Vector6d inv_sigma;
    for (int i = 0; i < 6; ++i) inv_sigma(i) = sigma(i) > tolerance ? 1 / sigma(i) : 0;
    const Matrix6d Jpinv = svd.matrixV() * inv_sigma.asDiagonal() * svd.matrixU().transpose();
    const Vector6d qdot = Jpinv * (ref.tail<6>() + K * e);
    logs.q[7 * k] = t;
    Vector6d::Map(&logs.q[7 * k + 1]) = q;
    logs.e[7 * k] = t;
    Vector6d::Map(&logs.e[7 * k + 1]) = e;
    logs.scope_p[4 * k] = t;
    Eigen::Vector3d::Map(&logs.scope_p[4 * k + 1]) = e.head<3>();
    logs.scope_o[4 * k] = t;
    Eigen::Vector3d::Map(&logs.scope_o[4 * k + 1]) = e.tail<3>();
    if (k < n) q += dt * qdot;
  }
}

void BM_Ur5PoseTrackingHandWritten(benchmark::State& state) {
  const PathTable table = read_path();
  const Ur5Joints arm = read_ur5();
  const long n = 6000;
  Ur5Logs logs(n + 1);
  double checksum = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    run_ur5_loop(table, arm, logs);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    checksum += logs.e[7 * n + 1];
    benchmark::DoNotOptimize(checksum);
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = static_cast<double>(n + 1);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(n + 1) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  state.counters["final_error"] = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(&logs.e[7 * n + 1]).norm();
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
BENCHMARK(BM_ScaraInverseDiagramToCsv)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraInverseDiagramWithoutSinks)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraInverseHandWritten)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraInverseHandWrittenChecked)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraTransposeDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScaraPseudoInverseDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ur5PoseTrackingDiagram)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ur5PoseTrackingHandWritten)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinematicsUpdateScara);
BENCHMARK(BM_JacobianInverseSvd4x4);

BENCHMARK_MAIN();
