// Continuous time: the computed-torque diagram with the arm as a continuous plant
// (diagrams/dynamics/computed_torque_continuous.json, two links, 3 s) per simulated second, with
// ode4 at dt = 1 ms against a hand-written fixed-size RK4 loop of the same equations (the same
// Dynamics library calls), and with ode45 at the diagram's tolerances (rtol 1e-10, atol 1e-12).
// benchmarks/scipy_computed_torque.py runs the same arm with SciPy's solve_ivp (RK45, same
// tolerances) for comparison.
//
//   build/benchmarks/continuous_benchmark
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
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
//
// With `shared_model` the model's B and h are computed once (inertia_and_effects) and stand for
// the plant's as well, as the diagram does where the controller's robot is the plant's (and as
// benchmarks/scipy_computed_torque.py does), and qdd is a fixed-size LLT solve.
void computed_torque_hand_rk4(benchmark::State& state, bool shared_model) {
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
    if (shared_model) {
      model.inertia_and_effects(q, qd, B, h);
      tau.noalias() = B * tau_prime;
      tau += h;
      const Eigen::Matrix2d B2 = B;
      const V2 rhs = tau - h;
      qdd = B2.llt().solve(rhs);
    } else {
      model.inertia_matrix(q, B);
      model.nonlinear_effects(q, qd, h);
      tau.noalias() = B * tau_prime;
      tau += h;
      arm.forward_dynamics(q, qd, tau, qdd);
    }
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

void BM_ComputedTorqueHandRK4(benchmark::State& state) { computed_torque_hand_rk4(state, false); }
void BM_ComputedTorqueHandRK4SharedModel(benchmark::State& state) { computed_torque_hand_rk4(state, true); }

// The two-link arm of diagrams/robots/planar2.json in closed form (B and h written out, as in
// benchmarks/scipy_computed_torque.py), the controller's model and the plant each evaluated (as
// the diagram's two blocks are), a 2x2 Cholesky solve, RK4 at h = 1 ms over 3 s, recording q:
// the limit for code written by hand for this one arm.
void BM_ComputedTorqueClosedFormRK4(benchmark::State& state) {
  const double m1 = 5, m2 = 3, a1 = 1, l1 = 0.5, l2 = 0.5, I1 = 5 * 1.0012 / 12, I2 = 3 * 1.0012 / 12, g = 9.81;
  const double pi = 3.14159265358979323846, kp = 100, kv = 20, t1 = 2;
  const double qi[2] = {-pi / 2, 0}, qf[2] = {0, pi / 2};
  const auto model = [&](const double* q, const double* qd, double B[4], double h[2]) {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]), c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    B[0] = I1 + m1 * l1 * l1 + I2 + m2 * (a1 * a1 + l2 * l2 + 2 * a1 * l2 * c2);
    B[1] = B[2] = I2 + m2 * (l2 * l2 + a1 * l2 * c2);
    B[3] = I2 + m2 * l2 * l2;
    const double hh = -m2 * a1 * l2 * s2;
    h[0] = hh * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + (m1 * l1 + m2 * a1) * g * c1 + m2 * l2 * g * c12;
    h[1] = -hh * qd[0] * qd[0] + m2 * l2 * g * c12;
  };
  const auto f = [&](double t, const double* x, double* dx) {
    const double s = std::clamp(t / t1, 0.0, 1.0), in = t > 0 && t < t1 ? 1.0 : 0.0;
    double tau_prime[2];
    for (int i = 0; i < 2; ++i) {
      const double d = qf[i] - qi[i];
      const double pos = qi[i] + d * (3 * s * s - 2 * s * s * s), vel = d * (6 * s - 6 * s * s) / t1 * in;
      tau_prime[i] = d * (6 - 12 * s) / (t1 * t1) * in + kv * (vel - x[2 + i]) + kp * (pos - x[i]);
    }
    double B[4], h[2], Bp[4], hp[2];
    model(x, x + 2, B, h);
    const double tau0 = B[0] * tau_prime[0] + B[2] * tau_prime[1] + h[0];
    const double tau1 = B[1] * tau_prime[0] + B[3] * tau_prime[1] + h[1];
    model(x, x + 2, Bp, hp);
    const double l00 = std::sqrt(Bp[0]), l10 = Bp[1] / l00, l11 = std::sqrt(Bp[3] - l10 * l10);
    const double y0 = (tau0 - hp[0]) / l00, y1 = (tau1 - hp[1] - l10 * y0) / l11 / l11;
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = (y0 - l10 * y1) / l00;
    dx[3] = y1;
  };
  const double dt = 0.001;
  const long steps = 3000;
  std::vector<double> log(static_cast<std::size_t>(3 * (steps + 1)));
  for (auto _ : state) {
    double x[4] = {qi[0], qi[1], 0, 0};
    for (long k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      log[3 * k] = t;
      log[3 * k + 1] = x[0];
      log[3 * k + 2] = x[1];
      if (k == steps) break;
      double k1[4], k2[4], k3[4], k4[4], xi[4];
      f(t, x, k1);
      for (int i = 0; i < 4; ++i) xi[i] = x[i] + dt / 2 * k1[i];
      f(t + dt / 2, xi, k2);
      for (int i = 0; i < 4; ++i) xi[i] = x[i] + dt / 2 * k2[i];
      f(t + dt / 2, xi, k3);
      for (int i = 0; i < 4; ++i) xi[i] = x[i] + dt * k3[i];
      f(t + dt, xi, k4);
      for (int i = 0; i < 4; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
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
BENCHMARK(BM_ComputedTorqueHandRK4SharedModel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComputedTorqueClosedFormRK4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComputedTorqueDiagram, ode45, std::string("ode45"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
