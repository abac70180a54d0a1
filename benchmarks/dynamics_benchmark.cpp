// Rigid-body dynamics per call: RNEA (inverse dynamics), CRBA (B(q)), h(q, qd), G(q), the
// Christoffel C matrix and forward dynamics (CRBA + RNEA + Cholesky), for 2, 6 and 12 joint
// arms with random DH parameters and full inertias (one prismatic joint from 6 joints on).
//
//   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release && cmake --build build-bench \
//     --target dynamics_benchmark && ./build-bench/benchmarks/dynamics_benchmark
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "blocks/robotics/robot/dynamics.hpp"

namespace {

using blockrun::robot::Dynamics;
using blockrun::robot::Joint;
using blockrun::robot::JointType;
using blockrun::robot::Robot;
using Eigen::MatrixXd;
using Eigen::VectorXd;

Robot random_arm(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(-0.5, 0.5), ang(-3.1, 3.1), mass(0.5, 4.0),
      com(-0.2, 0.2), mom(0.01, 0.3);
  std::normal_distribution<double> nrm(0, 1);
  Robot r;
  for (int i = 0; i < n; ++i) {
    Joint j;
    j.type = (n >= 6 && i == 2) ? JointType::Prismatic : JointType::Revolute;
    j.a = len(rng);
    j.alpha = ang(rng);
    if (j.type == JointType::Revolute) {
      j.d = len(rng);
    } else {
      j.theta = ang(rng);
    }
    j.offset = 0.1;
    j.mass = mass(rng);
    j.com = Eigen::Vector3d(com(rng), com(rng), com(rng));
    const double x = mom(rng), y = mom(rng), z = mom(rng);
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(nrm(rng), nrm(rng), nrm(rng), nrm(rng)).normalized().toRotationMatrix();
    j.inertia = R * Eigen::Vector3d(y + z, x + z, x + y).asDiagonal() * R.transpose();
    j.has_inertia = true;
    r.joints.push_back(j);
  }
  return r;
}

// A pool of random states, cycled through so the work cannot be hoisted out of the loop.
struct States {
  static constexpr int kCount = 64;
  std::vector<VectorXd> q, qd, qdd;
  explicit States(int n) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < kCount; ++k) {
      q.push_back(VectorXd::NullaryExpr(n, [&] { return 3.0 * u(rng); }));
      qd.push_back(VectorXd::NullaryExpr(n, [&] { return 2.0 * u(rng); }));
      qdd.push_back(VectorXd::NullaryExpr(n, [&] { return 5.0 * u(rng); }));
    }
  }
};

void BM_RNEA(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  VectorXd tau(n);
  int k = 0;
  for (auto _ : state) {
    dyn.inverse_dynamics(s.q[k], s.qd[k], s.qdd[k], tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

void BM_CRBA(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  MatrixXd B(n, n);
  int k = 0;
  for (auto _ : state) {
    dyn.inertia_matrix(s.q[k], B);
    benchmark::DoNotOptimize(B.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

void BM_NonlinearEffects(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  VectorXd h(n);
  int k = 0;
  for (auto _ : state) {
    dyn.nonlinear_effects(s.q[k], s.qd[k], h);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

void BM_Gravity(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  VectorXd g(n);
  int k = 0;
  for (auto _ : state) {
    dyn.gravity_torques(s.q[k], g);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

void BM_CoriolisMatrix(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  MatrixXd C(n, n);
  int k = 0;
  for (auto _ : state) {
    dyn.coriolis_matrix(s.q[k], s.qd[k], C);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

void BM_ForwardDynamics(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Dynamics dyn(random_arm(n, 42));
  const States s(n);
  VectorXd qdd(n);
  int k = 0;
  for (auto _ : state) {
    // qdd (the pool's) doubles as a torque vector.
    dyn.forward_dynamics(s.q[k], s.qd[k], s.qdd[k], qdd);
    benchmark::DoNotOptimize(qdd.data());
    benchmark::ClobberMemory();
    k = (k + 1) % States::kCount;
  }
}

BENCHMARK(BM_RNEA)->Arg(2)->Arg(6)->Arg(12);
BENCHMARK(BM_CRBA)->Arg(2)->Arg(6)->Arg(12);
BENCHMARK(BM_ForwardDynamics)->Arg(2)->Arg(6)->Arg(12);
BENCHMARK(BM_NonlinearEffects)->Arg(2)->Arg(6)->Arg(12);
BENCHMARK(BM_Gravity)->Arg(2)->Arg(6)->Arg(12);
BENCHMARK(BM_CoriolisMatrix)->Arg(2)->Arg(6)->Arg(12);

}  // namespace

BENCHMARK_MAIN();
