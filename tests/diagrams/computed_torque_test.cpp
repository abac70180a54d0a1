// The lecture's control-partitioned scheme (diagrams/dynamics/computed_torque.json) and the
// free-falling arm (diagrams/dynamics/free_fall.json), run through the library API.
//
// Why the tracking error has the size it has. The controller's model is the plant's, and both are
// evaluated at the same (q_k, qd_k), so at every step the plant's acceleration is exactly
//   qdd_k = qdd_d + Kv (qd_d - qd_k) + Kp (q_d - q_k):
// the model-based law cancels the dynamics exactly, and all that is left is forward Euler on
// qdd -> qd -> q. Against the continuous flow each step loses dt^2/2 qdd_d in q and dt^2/2 qddd_d
// in qd, which over 1/dt steps acts like the disturbance (to first order in dt)
//   e'' + Kv e' + Kp e = dt (Kv qdd_d / 2 + qddd_d),    e = q_d - q.
// The cubic's qdd_d is a ramp (qddd_d constant), and for a ramp w the stable error dynamics settle
// on e = w/Kp - Kv w'/Kp^2:
//   e(t) = dt/(2 Kp) [Kv qdd_d(t) + (2 - Kv^2/Kp) qddd_d],
// first order in dt (halving dt halves it), and 1/Kp. A wrong model adds an O(1) disturbance
// B^-1 ((B^ - B) tau' + h^ - h), independent of dt; at rest it leaves the steady error
// e = B^(q)^-1 (G(q) - G^(q)) / Kp.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/simulator.hpp"

namespace computed_torque_test {
namespace {

using blockrun::Json;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kDiagrams = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/";

const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

blockrun::robot::Robot load_robot(const std::string& name) {
  return blockrun::robot::robot_from_file(kDiagrams + "robots/" + name + ".json", name);
}

struct DiagramRun {
  std::unique_ptr<blockrun::Simulator> sim;
  blockrun::RunResult result;
  MatrixXd log(const std::string& name) const { return sim->log(name); }
};

// Runs diagrams/<relative> with `--set` overrides, after `edit` (if any) has changed the file's
// JSON: it is then loaded from text under the file's own path, so its relative paths hold.
DiagramRun run_edited(const std::string& relative, std::vector<std::pair<std::string, Json>> overrides,
                      const std::function<void(Json&)>& edit) {
  const std::string path = kDiagrams + relative;
  std::shared_ptr<const blockrun::Diagram> model;
  if (edit) {
    std::ifstream in(path);
    Json d = Json::parse(in);
    edit(d);
    model = blockrun::load_diagram_text(d.dump(2), path, registry());
  } else {
    model = blockrun::load_diagram(path, registry());
  }
  blockrun::CompileOptions options;
  options.overrides = std::move(overrides);
  DiagramRun run;
  run.sim = std::make_unique<blockrun::Simulator>(blockrun::compile(*model, registry(), options));
  run.result = run.sim->run();
  EXPECT_TRUE(run.result.completed) << (run.result.failure ? run.result.failure->what() : "");
  return run;
}

// The same with another simulation.dt, if dt > 0.
DiagramRun run_diagram(const std::string& relative, std::vector<std::pair<std::string, Json>> overrides = {}, double dt = 0) {
  if (dt <= 0) return run_edited(relative, std::move(overrides), {});
  return run_edited(relative, std::move(overrides), [dt](Json& d) { d["simulation"]["dt"] = dt; });
}

// max over rows with t >= t_from of max_i |value_i|.
double max_abs_after(const MatrixXd& log, double t_from = -1e300) {
  double worst = 0;
  for (Eigen::Index r = 0; r < log.rows(); ++r)
    if (log(r, 0) >= t_from - 1e-12) worst = std::max(worst, log.row(r).tail(log.cols() - 1).cwiseAbs().maxCoeff());
  return worst;
}

// The row logged at time t (the logs hit every step).
Eigen::Index row_at(const MatrixXd& log, double t) {
  for (Eigen::Index r = 0; r < log.rows(); ++r)
    if (std::abs(log(r, 0) - t) < 1e-9) return r;
  ADD_FAILURE() << "no row at t = " << t;
  return 0;
}

// The diagram's desired trajectory: the cubic from q_initial to q_final over [t0, t1] = [0, 2].
struct Cubic {
  VectorXd qi = (VectorXd(2) << -M_PI / 2, 0).finished();
  VectorXd qf = (VectorXd(2) << 0, M_PI / 2).finished();
  double t0 = 0, t1 = 2;
  VectorXd acc(double t) const {
    const double T = t1 - t0, s = (t - t0) / T;
    if (t < t0 || t > t1) return VectorXd::Zero(2);
    return 6.0 * (qf - qi) / (T * T) * (1 - 2 * s);
  }
  VectorXd jerk() const {
    const double T = t1 - t0;
    return -12.0 * (qf - qi) / (T * T * T);
  }
};

constexpr double kKp = 100, kKv = 20;

// The first-order prediction of the header: e(t) = dt/(2 Kp) [Kv qdd_d(t) + (2 - Kv^2/Kp) qddd_d].
VectorXd predicted_error(double t, double dt) {
  const Cubic c;
  return dt / (2 * kKp) * (kKv * c.acc(t) + (2 - kKv * kKv / kKp) * c.jerk());
}

TEST(ComputedTorque, TracksToTheLevelForwardEulerAllows) {
  const DiagramRun run = run_diagram("dynamics/computed_torque.json");
  const MatrixXd e = run.log("log_error"), q = run.log("log_q"), qdes = run.log("log_q_desired");
  ASSERT_EQ(e.rows(), 3001);
  ASSERT_EQ(e.cols(), 3);
  // The logged error is q_d - q (the servo law's E), and the arm really moves: 90 degrees per joint.
  EXPECT_LT((e.rightCols(2) - (qdes.rightCols(2) - q.rightCols(2))).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(q(q.rows() - 1, 1), 0.0, 1e-6);
  EXPECT_NEAR(q(q.rows() - 1, 2), M_PI / 2, 1e-6);

  const double worst = max_abs_after(e);
  const double after_1s = max_abs_after(e, 1.0);
  const Eigen::Index r1 = row_at(e, 1.0), r2 = row_at(e, 2.0 - 0.001);
  std::cout << "[ computed torque, right model, dt = 1 ms ] max |e| = " << worst << " rad, after 1 s " << after_1s
            << " rad; e(1 s) = " << e.row(r1).tail(2) << ", e(2 s - dt) = " << e.row(r2).tail(2)
            << ", e(3 s) = " << e.row(e.rows() - 1).tail(2) << "\n";
  // The level forward Euler at 1 ms allows: measured 2.1214e-4 rad (reached as t -> t1, where
  // qdd_d = -6 (pi/2)/4 and the disturbance is largest); bound just above it.
  EXPECT_LT(worst, 2.13e-4);
  EXPECT_GT(worst, 2.0e-4);  // not a vacuous bound: the error is there, and it is the Euler error
  EXPECT_LT(after_1s, 2.13e-4);
  // It is the predicted first-order error, in size and sign, at t = 1 s (qdd_d = 0) and at t1 - dt.
  for (const Eigen::Index r : {r1, r2}) {
    const VectorXd expected = predicted_error(e(r, 0), 0.001);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(e(r, 1 + i), expected(i), 0.02 * std::abs(expected(i))) << "t = " << e(r, 0) << " joint " << i + 1;
  }
  // After t1 the reference stops, the disturbance goes, and the error dies out (e^-10 per second).
  EXPECT_LT(e.row(e.rows() - 1).tail(2).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(ComputedTorque, HalvingDtHalvesTheError) {
  std::vector<double> worst;
  for (const double dt : {0.002, 0.001, 0.0005, 0.00025}) worst.push_back(max_abs_after(run_diagram("dynamics/computed_torque.json", {}, dt).log("log_error")));
  std::cout << "[ computed torque, dt halving ] max |e| at dt = 2, 1, 0.5, 0.25 ms: " << worst[0] << ", " << worst[1]
            << ", " << worst[2] << ", " << worst[3] << "; ratios " << worst[0] / worst[1] << ", " << worst[1] / worst[2]
            << ", " << worst[2] / worst[3] << "\n";
  // First order: each halving halves the error (measured ratios 2.0007, 2.0004, 2.0002).
  for (std::size_t i = 0; i + 1 < worst.size(); ++i) EXPECT_NEAR(worst[i] / worst[i + 1], 2.0, 0.01) << i;
}

TEST(ComputedTorque, TheLoggedTorqueIsTheModelBasedLawOfTheServoLaw) {
  // tau_k = B(q_k) (qdd_d + Kv (qd_d - qd_k) + Kp (q_d - q_k)) + h(q_k, qd_k), re-computed from the
  // logs with the Dynamics library: the Sums' signs and the Product's order are what they should be.
  const DiagramRun run = run_diagram("dynamics/computed_torque.json");
  const MatrixXd q = run.log("log_q"), qd = run.log("log_qd"), qdes = run.log("log_q_desired"),
                 qddes = run.log("log_qd_desired"), tau = run.log("log_tau");
  blockrun::robot::Dynamics dyn(load_robot("planar2"));
  MatrixXd B(2, 2);
  VectorXd h(2);
  double worst = 0;
  for (const Eigen::Index r : {Eigen::Index(1), Eigen::Index(500), Eigen::Index(1234), Eigen::Index(1999), Eigen::Index(2500)}) {
    const VectorXd qk = q.row(r).tail(2).transpose(), qdk = qd.row(r).tail(2).transpose();
    const VectorXd tau_prime = Cubic().acc(q(r, 0)) + kKv * (qddes.row(r).tail(2).transpose() - qdk) +
                               kKp * (qdes.row(r).tail(2).transpose() - qk);
    dyn.inertia_matrix(qk, B);
    dyn.nonlinear_effects(qk, qdk, h);
    const VectorXd expected = B * tau_prime + h;
    worst = std::max(worst, (tau.row(r).tail(2).transpose() - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-10);
  // And the plant integrates by forward Euler: q_{k+1} = q_k + dt qd_k.
  const Eigen::Index k = 1500;
  EXPECT_NEAR(q(k + 1, 1), q(k, 1) + 0.001 * qd(k, 1), 1e-15);
  // The torques stay those of a 5 kg + 3 kg arm (measured peak 54.2 N m, joint 1 near q_f).
  EXPECT_LT(max_abs_after(tau), 60.0);
  EXPECT_GT(max_abs_after(tau), 40.0);
}

TEST(ComputedTorque, AWrongModelTracksWorseButStaysBounded) {
  const std::vector<std::pair<std::string, Json>> heavy = {{"controller_robot", "planar2_heavy"}};
  const DiagramRun right = run_diagram("dynamics/computed_torque.json");
  const DiagramRun wrong = run_diagram("dynamics/computed_torque.json", heavy);
  const MatrixXd e = wrong.log("log_error"), q = wrong.log("log_q");
  const double worst_right = max_abs_after(right.log("log_error"));
  const double worst = max_abs_after(e), after_1s = max_abs_after(e, 1.0);
  const Eigen::Index last = e.rows() - 1;
  std::cout << "[ computed torque, model 20 % heavy ] max |e| = " << worst << " rad (right model " << worst_right
            << ", x" << worst / worst_right << "), after 1 s " << after_1s << ", e(3 s) = " << e.row(last).tail(2) << "\n";
  // Measured 2.0745e-2 rad: about 100 times the right model's, still about 1.2 degrees.
  EXPECT_GT(worst, 50 * worst_right);
  EXPECT_LT(worst, 2.1e-2);
  EXPECT_GT(worst, 2.0e-2);
  // At rest at q_f the heavier model over-compensates gravity by 20 %:
  //   e = B^(q)^-1 (G(q) - G^(q)) / Kp.
  blockrun::robot::Dynamics plant(load_robot("planar2")), model(load_robot("planar2_heavy"));
  const VectorXd qk = q.row(last).tail(2).transpose();
  VectorXd G(2), G_model(2);
  MatrixXd B_model(2, 2);
  plant.gravity_torques(qk, G);
  model.gravity_torques(qk, G_model);
  model.inertia_matrix(qk, B_model);
  const VectorXd expected = B_model.ldlt().solve(G - G_model) / kKp;
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(e(last, 1 + i), expected(i), 0.01 * std::abs(expected(i))) << "joint " << i + 1;
  // The model error, not the integrator, sets it now: halving dt changes it by well under 1 %.
  const double worst_half = max_abs_after(run_diagram("dynamics/computed_torque.json", heavy, 0.0005).log("log_error"));
  std::cout << "[ computed torque, model 20 % heavy ] max |e| at dt = 0.5 ms: " << worst_half << "\n";
  EXPECT_NEAR(worst_half / worst, 1.0, 0.005);
}

// The textbook two-link arm with point masses, its inertia matrices written as
// zero. Before, a zero inertia was refused as "not positive definite" (the arm could only be
// written with the inertia left out). The masses sit at the rods' middles, l1 = l2 = a/2 = 0.5 m.
Json planar2_with(const std::function<void(Json& joint)>& edit) {
  std::ifstream in(kDiagrams + "robots/planar2.json");
  Json robot = Json::parse(in);
  for (Json& joint : robot["joints"]) edit(joint);
  return robot;
}

// Siciliano et al. sec. 7.3.2 with I1 = I2 = 0 (no motors): tau = B(q) qdd + C(q, qd) qd + G(q).
VectorXd point_mass_closed_form(const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
  const double m1 = 5, m2 = 3, a1 = 1, l1 = 0.5, l2 = 0.5, g = 9.81;
  const double c1 = std::cos(q(0)), c2 = std::cos(q(1)), s2 = std::sin(q(1)), c12 = std::cos(q(0) + q(1));
  Eigen::Matrix2d B, C;
  B(0, 0) = m1 * l1 * l1 + m2 * (a1 * a1 + l2 * l2 + 2 * a1 * l2 * c2);
  B(0, 1) = B(1, 0) = m2 * (l2 * l2 + a1 * l2 * c2);
  B(1, 1) = m2 * l2 * l2;
  const double h = -m2 * a1 * l2 * s2;
  C << h * qd(1), h * (qd(0) + qd(1)), -h * qd(0), 0;
  const Eigen::Vector2d G((m1 * l1 + m2 * a1) * g * c1 + m2 * l2 * g * c12, m2 * l2 * g * c12);
  return B * qdd + C * qd + G;
}

TEST(ComputedTorque, WithPointMassesAZeroInertiaIsAcceptedAndMatchesTheClosedForm) {
  const Json zero = Json::array({Json::array({0, 0, 0}), Json::array({0, 0, 0}), Json::array({0, 0, 0})});
  const Json point_masses = planar2_with([&](Json& joint) { joint["inertia"] = zero; });
  const DiagramRun run = run_edited("dynamics/computed_torque.json", {},
                                    [&](Json& d) { d["robots"]["planar2"] = point_masses; });
  ASSERT_TRUE(run.result.completed);
  const MatrixXd q = run.log("log_q"), qd = run.log("log_qd"), qdes = run.log("log_q_desired"),
                 qddes = run.log("log_qd_desired"), tau = run.log("log_tau"), e = run.log("log_error");
  ASSERT_EQ(tau.rows(), 3001);
  // The logged torque is the closed form's at the logged state, with the servo law's qdd.
  double worst = 0;
  for (Eigen::Index r = 0; r < tau.rows(); r += 7) {
    const VectorXd qk = q.row(r).tail(2).transpose(), qdk = qd.row(r).tail(2).transpose();
    const VectorXd tau_prime = Cubic().acc(q(r, 0)) + kKv * (qddes.row(r).tail(2).transpose() - qdk) +
                               kKp * (qdes.row(r).tail(2).transpose() - qk);
    worst = std::max(worst, (tau.row(r).tail(2).transpose() - point_mass_closed_form(qk, qdk, tau_prime)).cwiseAbs().maxCoeff());
  }
  std::cout << "[ computed torque, point masses ] max |tau - closed form| = " << worst << " N m, max |e| = "
            << max_abs_after(e) << " rad\n";
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(max_abs_after(tau), 10.0);  // the arm is loaded: 4 kg m of gravity torque and more
  // The law cancels this model as exactly as the rods': the same Euler-level error as the
  // right-model run (2.1214e-4 rad there), the same first-order prediction at t = 1 s.
  EXPECT_LT(max_abs_after(e), 2.13e-4);
  EXPECT_GT(max_abs_after(e), 2.0e-4);
  const Eigen::Index r1 = row_at(e, 1.0);
  const VectorXd expected = predicted_error(1.0, 0.001);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(e(r1, 1 + i), expected(i), 0.02 * std::abs(expected(i))) << "joint " << i + 1;
  // And it is the arm that could be written before only with the inertia left out: the same
  // logs, bit for bit.
  const Json left_out = planar2_with([](Json& joint) { joint.erase("inertia"); });
  const DiagramRun before = run_edited("dynamics/computed_torque.json", {},
                                       [&](Json& d) { d["robots"]["planar2"] = left_out; });
  EXPECT_EQ((before.log("log_tau") - tau).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((before.log("log_q") - q).cwiseAbs().maxCoeff(), 0.0);
}

// Energy of the free-falling arm: the logged E (ManipulatorEnergy) against E(q, qd) recomputed with
// Dynamics::total_energy, and its drift for the two integrator arrangements.
struct Drift {
  double max_abs = 0;  // max_k |E_k - E_0|
  double final = 0;    // E_N - E_0
};

Drift energy_drift(const DiagramRun& run) {
  const MatrixXd q = run.log("log_q"), qd = run.log("log_qd"), E = run.log("log_energy");
  blockrun::robot::Dynamics dyn(load_robot("planar2"));
  Drift d;
  const double E0 = E(0, 1);
  double mismatch = 0;
  for (Eigen::Index r = 0; r < E.rows(); ++r) {
    d.max_abs = std::max(d.max_abs, std::abs(E(r, 1) - E0));
    if (r % 997 == 0) {
      const VectorXd qk = q.row(r).tail(2).transpose(), qdk = qd.row(r).tail(2).transpose();
      mismatch = std::max(mismatch, std::abs(dyn.total_energy(qk, qdk) - E(r, 1)));
    }
  }
  EXPECT_LT(mismatch, 1e-12);
  d.final = E(E.rows() - 1, 1) - E0;
  return d;
}

TEST(FreeFall, SemiImplicitEulerDriftsTenTimesLessThanExplicitEuler) {
  const DiagramRun semi = run_diagram("dynamics/free_fall.json");
  const DiagramRun expl = run_diagram("dynamics/free_fall.json", {{"position_method", "forward_euler"}});
  ASSERT_EQ(semi.log("log_energy").rows(), 100001);
  const Drift s = energy_drift(semi), x = energy_drift(expl);
  // The energy the arm can trade: from rest at 45 degrees down to hanging, 7 kg m * g * (1 - sin 45) = 20.1 J.
  blockrun::robot::Dynamics dyn(load_robot("planar2"));
  const VectorXd q0 = (VectorXd(2) << -M_PI / 4, 0).finished(), down = (VectorXd(2) << -M_PI / 2, 0).finished();
  const double swing = dyn.potential_energy(q0) - dyn.potential_energy(down);
  EXPECT_NEAR(swing, 9.81 * (5 * 0.5 + 3 * 1.5) * (1 - std::sqrt(0.5)), 1e-9);
  std::cout << "[ free fall, dt = 0.1 ms, 10 s ] |E - E0| max: semi-implicit " << s.max_abs << " J (final " << s.final
            << "), explicit " << x.max_abs << " J (final " << x.final << "); swing energy " << swing << " J\n";
  // Measured: semi-implicit 1.358e-2 J (0.07 % of the swing), explicit 1.542e-1 J (0.8 %), growing
  // steadily (its final value is its largest). The semi-implicit error grows too, only slowly
  // (about 0.012 J/s at dt = 1 ms against explicit Euler's 0.22 J/s, over 80 s): with B(q)
  // changing along the motion and velocity-dependent Coriolis terms, Euler in (q, qd) is not
  // symplectic; for a constant B it is (the pendulum test below).
  EXPECT_LT(s.max_abs, 1.4e-2);
  EXPECT_LT(x.max_abs, 1.6e-1);
  EXPECT_GT(x.max_abs, 10 * s.max_abs);
  EXPECT_GT(x.final, 0.99 * x.max_abs);  // explicit Euler only gains energy
  // The arm really swings: link 1 passes below the hanging position.
  EXPECT_LT(semi.log("log_q").col(1).minCoeff(), -M_PI / 2);
}

TEST(FreeFall, ReleasedHorizontalBothArrangementsDrift) {
  // The (q, qd) semi-implicit arrangement is symplectic only for a constant B; released horizontal
  // the arm whips and B(q) changes a lot, and both drift, the semi-implicit one about half as fast.
  const std::vector<std::pair<std::string, Json>> horizontal = {{"q0", Json::array({0, 0})}};
  auto with = horizontal;
  with.emplace_back("position_method", "forward_euler");
  const Drift s = energy_drift(run_diagram("dynamics/free_fall.json", horizontal));
  const Drift x = energy_drift(run_diagram("dynamics/free_fall.json", with));
  std::cout << "[ free fall from horizontal, dt = 0.1 ms, 10 s ] |E - E0| max: semi-implicit " << s.max_abs
            << " J, explicit " << x.max_abs << " J\n";
  // Measured 0.249 J and 0.457 J (of 68.7 J swing).
  EXPECT_LT(s.max_abs, 0.26);
  EXPECT_LT(x.max_abs, 0.47);
  EXPECT_LT(s.max_abs, 0.6 * x.max_abs);
}

TEST(FreeFall, ForAPendulumSemiImplicitEulerIsSymplecticAndItsEnergyErrorStaysBounded) {
  // Link 1 alone (B constant, no Coriolis term): semi-implicit Euler is the symplectic Euler
  // method; its energy error oscillates within a band of O(dt) and does not grow.
  const auto pendulum = [](Json& d) {
    std::ifstream in(kDiagrams + "robots/planar2.json");
    Json robot = Json::parse(in);
    robot["joints"].erase(1);
    d["robots"]["planar2"] = robot;
    d["parameters"]["q0"] = Json::array({0});
    d["simulation"] = {{"dt", 0.001}, {"t_final", 60.0}};
    for (Json& b : d["blocks"]) {
      if (b["name"] == "tau") b["params"]["value"] = Json::array({0});
      if (b["name"] == "qd") b["params"]["initial"] = Json::array({0});
      if (b["name"] == "log_q" || b["name"] == "log_qd") b["params"].erase("labels");
    }
  };
  std::vector<std::vector<double>> windows;  // max |E - E0| in each 10 s of the run
  for (const char* method : {"backward_euler", "forward_euler"}) {
    const DiagramRun run = run_edited("dynamics/free_fall.json", {{"position_method", method}}, pendulum);
    const MatrixXd E = run.log("log_energy");
    ASSERT_EQ(E.rows(), 60001);
    std::vector<double> w(6, 0.0);
    for (Eigen::Index r = 0; r < E.rows(); ++r) {
      const std::size_t i = std::min<std::size_t>(5, static_cast<std::size_t>(r / 10000));
      w[i] = std::max(w[i], std::abs(E(r, 1) - E(0, 1)));
    }
    windows.push_back(w);
  }
  const auto& s = windows[0];
  const auto& x = windows[1];
  std::cout << "[ free fall, one link, dt = 1 ms, 60 s ] max |E - E0| per 10 s: semi-implicit " << s[0] << " .. "
            << s[5] << " J, explicit " << x[0] << " .. " << x[5] << " J\n";
  // Measured: semi-implicit 0.0413 J in every window; explicit 2.44 J in the first, 15.3 J in the last.
  for (double v : s) {
    EXPECT_LT(v, 0.042);
    EXPECT_GT(v, 0.040);
  }
  EXPECT_GT(x[5], 5 * x[0]);
  EXPECT_GT(x[5], 300 * s[5]);
}

}  // namespace
}  // namespace computed_torque_test
