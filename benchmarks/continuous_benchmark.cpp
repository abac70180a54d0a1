// Continuous time: the computed-torque diagram with the arm as a continuous plant
// (diagrams/dynamics/computed_torque_continuous.json, two links, 3 s) per simulated second, with
// ode4 at dt = 1 ms against a hand-written fixed-size RK4 loop of the same equations (the same
// Dynamics library calls), and with ode45 at the diagram's tolerances (rtol 1e-10, atol 1e-12).
// benchmarks/scipy_computed_torque.py runs the same arm with SciPy's solve_ivp (RK45, same
// tolerances) for comparison.
//
//   build/benchmarks/continuous_benchmark
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "blockrun.hpp"
#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"

using namespace blockrun;

namespace {

const std::string kDiagram = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/dynamics/computed_torque_continuous.json";

// The diagram without its sinks' pictures (no out dir), with `solver` in place of its own.
Simulator diagram_with(const std::string& solver) {
  std::ifstream in(kDiagram);
  std::stringstream text;
  text << in.rdbuf();
  Json d = Json::parse(text.str());
  d["simulation"]["solver"] = solver;
  if (solver != "ode45") {
    d["simulation"].erase("rtol");
    d["simulation"].erase("atol");
  }
  const Registry registry = standard_registry();
  auto model = load_diagram_text(d.dump(), kDiagram, registry);
  return Simulator(compile(*model, registry));
}

void BM_ComputedTorqueDiagram(benchmark::State& state, const std::string& solver) {
  Simulator sim = diagram_with(solver);
  const double seconds = sim.program().t_final() - sim.program().t_start();
  long evaluations = 0;
  for (auto _ : state) {
    const RunResult r = sim.run();
    if (!r.completed) state.SkipWithError("run failed");
    evaluations = r.derivative_evaluations;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["us_per_simulated_s"] =
      benchmark::Counter(seconds * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The same equations by hand: x = (q, qd), x' = (qd, B^-1 (tau - h)) with tau = B tau' + h and
// tau' = qdd_d + Kv (qd_d - qd) + Kp (q_d - q), the cubic from q_initial to q_final over [0, 2] s,
// fixed-size RK4 at h = 1 ms over 3 s, recording q each step as the diagram's logs do.
void BM_ComputedTorqueHandRK4(benchmark::State& state) {
  robot::Dynamics arm(robot::robot_from_file(std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/planar2.json", "planar2"));
  robot::Dynamics model(robot::robot_from_file(std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/planar2.json", "planar2"));
  using V2 = Eigen::Vector2d;
  using V4 = Eigen::Vector4d;
  const double pi = 3.14159265358979323846, kp = 100, kv = 20, t1 = 2;
  const V2 qi(-pi / 2, 0), qf(0, pi / 2);
  Eigen::VectorXd q(2), qd(2), tau(2), h(2), qdd(2), tau_prime(2);
  Eigen::MatrixXd B(2, 2);
  auto f = [&](double t, const V4& x) {
    const double s = std::clamp(t / t1, 0.0, 1.0), in = t > 0 && t < t1 ? 1.0 : 0.0;
    const V2 pos = qi + (qf - qi) * (3 * s * s - 2 * s * s * s);
    const V2 vel = (qf - qi) * (6 * s - 6 * s * s) / t1 * in;
    const V2 acc = (qf - qi) * (6 - 12 * s) / (t1 * t1) * in;
    q = x.head<2>();
    qd = x.tail<2>();
    tau_prime = acc + kv * (vel - qd) + kp * (pos - q);
    model.inertia_matrix(q, B);
    model.nonlinear_effects(q, qd, h);
    tau.noalias() = B * tau_prime;
    tau += h;
    arm.forward_dynamics(q, qd, tau, qdd);
    V4 dx;
    dx << x.tail<2>(), qdd;
    return dx;
  };
  const double dt = 0.001;
  const long steps = 3000;
  std::vector<double> log(static_cast<std::size_t>(3 * (steps + 1)));
  for (auto _ : state) {
    V4 x(qi(0), qi(1), 0, 0);
    for (long k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      log[3 * k] = t;
      log[3 * k + 1] = x(0);
      log[3 * k + 2] = x(1);
      if (k == steps) break;
      const V4 k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1), k3 = f(t + dt / 2, x + dt / 2 * k2),
               k4 = f(t + dt, x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    benchmark::DoNotOptimize(log.data());
    benchmark::ClobberMemory();
  }
  state.counters["us_per_simulated_s"] =
      benchmark::Counter(3.0 * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_ComputedTorqueDiagram, ode4, std::string("ode4"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComputedTorqueHandRK4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComputedTorqueDiagram, ode45, std::string("ode45"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
