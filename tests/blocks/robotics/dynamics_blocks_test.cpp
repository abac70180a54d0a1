// The dynamics blocks of docs/diagram-format.md#45-robotics (ManipulatorDynamics, ForwardDynamics, InverseDynamics) and
// ManipulatorEnergy, run through the engine: against the Dynamics library, against the two-link
// planar arm's closed form (hand-derived, independent of RNEA/CRBA), against each other, and
// their refusals and run failures.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/dynamics_support.hpp"
#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/simulator.hpp"

namespace dynamics_blocks_test {
namespace {

using blockrun::Json;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string robot_file(const std::string& name) {
  return std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/" + name + ".json";
}

blockrun::robot::Robot load_robot(const std::string& name) {
  return blockrun::robot::robot_from_file(robot_file(name), name);
}

const blockrun::Registry& registry() {
  static const blockrun::Registry r = blockrun::standard_registry();
  return r;
}

Json vector_json(const VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

struct Port {
  std::string name;
  VectorXd value;
};

// One step of a diagram: Constants c_<port> into `dut` (of `type`, on `robot`), a ToWorkspace
// log_<output> on every listed output. `robots` are the diagram's robots (name: file or object).
Json one_block(const std::string& type, const std::string& robot, const std::vector<Port>& inputs,
               const std::vector<std::string>& outputs, Json robots = nullptr) {
  if (robots.is_null()) {
    robots = Json::object();
    for (const char* r : {"planar2", "planar2_heavy", "planar3", "arm4", "scara"}) robots[r] = robot_file(r);
  }
  Json d = {{"blockrun", 1}, {"name", "dut"}, {"simulation", {{"dt", 0.001}, {"t_final", 0}}}, {"robots", robots}};
  Json blocks = Json::array(), links = Json::array();
  blocks.push_back({{"name", "dut"}, {"type", type}, {"params", {{"robot", robot}}}});
  for (const Port& in : inputs) {
    blocks.push_back({{"name", "c_" + in.name}, {"type", "Constant"}, {"params", {{"value", vector_json(in.value)}}}});
    links.push_back({{"from", "c_" + in.name}, {"to", "dut." + in.name}});
  }
  for (const std::string& out : outputs) {
    blocks.push_back({{"name", "log_" + out}, {"type", "ToWorkspace"}});
    links.push_back({{"from", "dut." + out}, {"to", "log_" + out}});
  }
  d["blocks"] = blocks;
  d["links"] = links;
  return d;
}

blockrun::Program compile_json(const Json& diagram) {
  const auto model =
      blockrun::load_diagram_text(diagram.dump(2), std::string(BLOCKRUN_SOURCE_DIR) + "/tests/dut.json", registry());
  return blockrun::compile(*model, registry());
}

// Runs one step; returns each output (rows x cols) read back from its log (row by row).
std::vector<MatrixXd> run_block(const std::string& type, const std::string& robot, const std::vector<Port>& inputs,
                                const std::vector<std::pair<std::string, std::pair<int, int>>>& outputs) {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.first);
  blockrun::Simulator sim(compile_json(one_block(type, robot, inputs, names)));
  const blockrun::RunResult result = sim.run();
  if (result.failure) throw *result.failure;
  std::vector<MatrixXd> values;
  for (const auto& [name, size] : outputs) {
    const MatrixXd log = sim.log("log_" + name);
    EXPECT_EQ(log.rows(), 1);
    EXPECT_EQ(log.cols(), 1 + size.first * size.second);
    MatrixXd v(size.first, size.second);
    for (int r = 0; r < size.first; ++r)
      for (int c = 0; c < size.second; ++c) v(r, c) = log(0, 1 + r * size.second + c);
    values.push_back(v);
  }
  return values;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string compile_error(const Json& diagram) {
  try {
    compile_json(diagram);
  } catch (const blockrun::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "the diagram compiled";
  return {};
}

// The two-link planar arm in a vertical plane, by hand (Siciliano et al., sec. 7.3.2; joints
// about z, gravity g along -y, link i of length a_i, mass m_i, centre of mass l_i from joint i,
// inertia I_i about z through the centre of mass):
//   B11 = I1 + m1 l1^2 + I2 + m2 (a1^2 + l2^2 + 2 a1 l2 c2)
//   B12 = I2 + m2 (l2^2 + a1 l2 c2),  B22 = I2 + m2 l2^2
//   h1 = -m2 a1 l2 s2 (2 qd1 qd2 + qd2^2) + (m1 l1 + m2 a1) g c1 + m2 l2 g c12
//   h2 =  m2 a1 l2 s2 qd1^2 + m2 l2 g c12
struct TwoLink {
  double a1, m1, l1, I1, m2, l2, I2, g;

  static TwoLink of(const blockrun::robot::Robot& r) {
    const auto& j1 = r.joints[0];
    const auto& j2 = r.joints[1];
    // com in DH frame i, at the link's far end, along -x: l_i = a_i + com_x.
    return {j1.a, j1.mass, j1.a + j1.com.x(), j1.inertia(2, 2), j2.mass, j2.a + j2.com.x(), j2.inertia(2, 2),
            -r.gravity.y()};
  }
  MatrixXd B(const VectorXd& q) const {
    const double c2 = std::cos(q(1));
    MatrixXd b(2, 2);
    b(0, 0) = I1 + m1 * l1 * l1 + I2 + m2 * (a1 * a1 + l2 * l2 + 2 * a1 * l2 * c2);
    b(0, 1) = b(1, 0) = I2 + m2 * (l2 * l2 + a1 * l2 * c2);
    b(1, 1) = I2 + m2 * l2 * l2;
    return b;
  }
  VectorXd h(const VectorXd& q, const VectorXd& qd) const {
    const double s2 = std::sin(q(1)), c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
    VectorXd v(2);
    v(0) = -m2 * a1 * l2 * s2 * (2 * qd(0) * qd(1) + qd(1) * qd(1)) + (m1 * l1 + m2 * a1) * g * c1 + m2 * l2 * g * c12;
    v(1) = m2 * a1 * l2 * s2 * qd(0) * qd(0) + m2 * l2 * g * c12;
    return v;
  }
};

VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

TEST(Planar2Robot, IsTheDocumentedArm) {
  const auto r = load_robot("planar2");
  ASSERT_EQ(r.dof(), 2);
  EXPECT_TRUE(r.gravity.isApprox(Eigen::Vector3d(0, -9.81, 0)));
  const TwoLink p = TwoLink::of(r);
  EXPECT_DOUBLE_EQ(p.a1, 1.0);
  EXPECT_DOUBLE_EQ(p.m1, 5.0);
  EXPECT_DOUBLE_EQ(p.m2, 3.0);
  EXPECT_DOUBLE_EQ(p.l1, 0.5);
  EXPECT_DOUBLE_EQ(p.l2, 0.5);
  EXPECT_NEAR(p.I1, 5 * 1.0012 / 12, 1e-15);
  EXPECT_NEAR(p.I2, 3 * 1.0012 / 12, 1e-15);
  // The wrong model: every mass and inertia x 1.2, the geometry unchanged.
  const auto heavy = load_robot("planar2_heavy");
  ASSERT_EQ(heavy.dof(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(heavy.joints[i].mass, 1.2 * r.joints[i].mass, 1e-12);
    EXPECT_TRUE(heavy.joints[i].inertia.isApprox(1.2 * r.joints[i].inertia, 1e-12));
    EXPECT_TRUE(heavy.joints[i].com.isApprox(r.joints[i].com));
    EXPECT_DOUBLE_EQ(heavy.joints[i].a, r.joints[i].a);
  }
}

const std::vector<std::pair<VectorXd, VectorXd>>& planar2_states() {
  static const std::vector<std::pair<VectorXd, VectorXd>> states = {
      {vec({0, 0}), vec({0, 0})},
      {vec({-M_PI / 2, 0}), vec({0, 0})},
      {vec({0.3, -1.1}), vec({0.7, -1.9})},
      {vec({2.4, 2.9}), vec({-3.0, 1.2})},
  };
  return states;
}

TEST(ManipulatorDynamics, MatchesTheTwoLinkClosedForm) {
  const TwoLink arm = TwoLink::of(load_robot("planar2"));
  for (const auto& [q, qd] : planar2_states()) {
    const auto out = run_block("ManipulatorDynamics", "planar2", {{"q", q}, {"qd", qd}}, {{"B", {2, 2}}, {"h", {2, 1}}});
    EXPECT_LT((out[0] - arm.B(q)).cwiseAbs().maxCoeff(), 1e-12) << "q = " << q.transpose() << "\n" << out[0];
    EXPECT_LT((out[1] - arm.h(q, qd)).cwiseAbs().maxCoeff(), 1e-12)
        << "q = " << q.transpose() << " qd = " << qd.transpose() << "\n" << out[1].transpose();
  }
  // Hanging straight down at rest nothing is needed to hold the arm: h = 0, and B is the
  // stretched arm's: B11 = I1 + m1 l1^2 + I2 + m2 (a1 + l2)^2.
  const auto down = run_block("ManipulatorDynamics", "planar2", {{"q", vec({-M_PI / 2, 0})}, {"qd", vec({0, 0})}},
                              {{"B", {2, 2}}, {"h", {2, 1}}});
  EXPECT_LT(down[1].norm(), 1e-12);
  EXPECT_NEAR(down[0](0, 0), 5 * 1.0012 / 12 + 5 * 0.25 + 3 * 1.0012 / 12 + 3 * 1.5 * 1.5, 1e-12);
}

TEST(ManipulatorDynamics, MatchesTheDynamicsLibraryOnA3dArm) {
  const auto robot = load_robot("arm4");
  blockrun::robot::Dynamics dyn(robot);
  const VectorXd q = vec({0.3, -0.8, 1.2, 0.5}), qd = vec({-0.4, 0.9, 0.2, -1.3});
  MatrixXd B(4, 4);
  VectorXd h(4);
  dyn.inertia_matrix(q, B);
  dyn.nonlinear_effects(q, qd, h);
  const auto out = run_block("ManipulatorDynamics", "arm4", {{"q", q}, {"qd", qd}}, {{"B", {4, 4}}, {"h", {4, 1}}});
  EXPECT_LT((out[0] - B).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((out[1] - h).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_GT(h.norm(), 1.0);  // the comparison means something: gravity and velocity terms are there
}

TEST(ForwardDynamics, SolvesTheTwoLinkClosedForm) {
  const TwoLink arm = TwoLink::of(load_robot("planar2"));
  const VectorXd tau = vec({12.0, -4.5});
  for (const auto& [q, qd] : planar2_states()) {
    const VectorXd expected = arm.B(q).ldlt().solve(tau - arm.h(q, qd));
    const auto out = run_block("ForwardDynamics", "planar2", {{"q", q}, {"qd", qd}, {"tau", tau}}, {{"qdd", {2, 1}}});
    EXPECT_LT((out[0] - expected).cwiseAbs().maxCoeff(), 1e-11 * std::max(1.0, expected.norm()))
        << "q = " << q.transpose() << ": " << out[0].transpose() << " vs " << expected.transpose();
  }
  // Released horizontal from rest the first link falls: qdd1 < 0 (towards -y).
  const auto fall = run_block("ForwardDynamics", "planar2", {{"q", vec({0, 0})}, {"qd", vec({0, 0})}, {"tau", vec({0, 0})}},
                              {{"qdd", {2, 1}}});
  EXPECT_LT(fall[0](0), -1.0);
}

TEST(InverseDynamics, IsBQddPlusHAndUndoesForwardDynamics) {
  const TwoLink arm = TwoLink::of(load_robot("planar2"));
  const VectorXd qdd = vec({-2.0, 3.5});
  for (const auto& [q, qd] : planar2_states()) {
    const VectorXd expected = arm.B(q) * qdd + arm.h(q, qd);
    const auto tau = run_block("InverseDynamics", "planar2", {{"q", q}, {"qd", qd}, {"qdd", qdd}}, {{"tau", {2, 1}}});
    EXPECT_LT((tau[0] - expected).cwiseAbs().maxCoeff(), 1e-11) << "q = " << q.transpose();
  }
  // On the 3-D arm: ForwardDynamics(q, qd, InverseDynamics(q, qd, qdd)) = qdd.
  const VectorXd q = vec({-0.2, 0.6, -1.0, 0.9}), qd = vec({1.1, -0.3, 0.5, 0.8}), qdd4 = vec({0.5, -1.5, 2.0, -0.7});
  const auto tau = run_block("InverseDynamics", "arm4", {{"q", q}, {"qd", qd}, {"qdd", qdd4}}, {{"tau", {4, 1}}});
  const auto back = run_block("ForwardDynamics", "arm4", {{"q", q}, {"qd", qd}, {"tau", VectorXd(tau[0])}}, {{"qdd", {4, 1}}});
  EXPECT_LT((back[0] - qdd4).cwiseAbs().maxCoeff(), 1e-10) << back[0].transpose();
  blockrun::robot::Dynamics dyn(load_robot("arm4"));
  VectorXd tau_lib(4);
  dyn.inverse_dynamics(q, qd, qdd4, tau_lib);
  EXPECT_LT((tau[0] - tau_lib).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(ManipulatorEnergy, IsTPlusUOfTheLibraryAndTheClosedForm) {
  const auto robot = load_robot("planar2");
  const TwoLink arm = TwoLink::of(robot);
  blockrun::robot::Dynamics dyn(robot);
  const VectorXd q = vec({0.3, -1.1}), qd = vec({0.7, -1.9});
  const auto out = run_block("ManipulatorEnergy", "planar2", {{"q", q}, {"qd", qd}}, {{"E", {1, 1}}, {"T", {1, 1}}, {"U", {1, 1}}});
  const double T = 0.5 * qd.dot(arm.B(q) * qd);
  // U = g (m1 y_c1 + m2 y_c2), y measured up.
  const double U = arm.g * (arm.m1 * arm.l1 * std::sin(q(0)) + arm.m2 * (arm.a1 * std::sin(q(0)) + arm.l2 * std::sin(q(0) + q(1))));
  EXPECT_NEAR(out[1](0, 0), T, 1e-12);
  EXPECT_NEAR(out[2](0, 0), U, 1e-12);
  EXPECT_NEAR(out[0](0, 0), T + U, 1e-12);
  EXPECT_NEAR(out[0](0, 0), dyn.total_energy(q, qd), 1e-12);
}

TEST(DynamicsBlocks, EveryInputIsDirectFeedthrough) {
  const VectorXd z = vec({0, 0});
  for (const std::string type : {"ManipulatorDynamics", "ForwardDynamics", "InverseDynamics", "ManipulatorEnergy"}) {
    std::vector<Port> inputs = {{"q", z}, {"qd", z}};
    if (type == "ForwardDynamics") inputs.push_back({"tau", z});
    if (type == "InverseDynamics") inputs.push_back({"qdd", z});
    const blockrun::Program program = compile_json(one_block(type, "planar2", inputs, {}));
    const blockrun::ProgramBlock* dut = program.find("dut");
    ASSERT_NE(dut, nullptr);
    ASSERT_EQ(dut->block->input_count(), static_cast<int>(inputs.size())) << type;
    for (int i = 0; i < dut->block->input_count(); ++i) {
      EXPECT_TRUE(dut->block->input_port(i).feedthrough) << type << " input " << i;
      EXPECT_EQ(dut->block->input_port(i).name, inputs[static_cast<std::size_t>(i)].name) << type;
    }
    EXPECT_FALSE(dut->block->has_state()) << type;
  }
  // So qdd fed straight back into tau is an algebraic loop, refused.
  Json d = one_block("ForwardDynamics", "planar2", {{"q", z}, {"qd", z}}, {});
  d["blocks"].push_back({{"name", "k"}, {"type", "Gain"}, {"params", {{"gain", 2}}}});
  d["links"].push_back({{"from", "dut.qdd"}, {"to", "k"}});
  d["links"].push_back({{"from", "k"}, {"to", "dut.tau"}});
  EXPECT_TRUE(contains(compile_error(d), "algebraic loop"));
}

TEST(DynamicsBlocks, RefuseARobotWithoutInertialParameters) {
  const VectorXd z4 = VectorXd::Zero(4);
  for (const std::string type : {"ManipulatorDynamics", "ForwardDynamics", "InverseDynamics", "ManipulatorEnergy"}) {
    std::vector<Port> inputs = {{"q", z4}, {"qd", z4}};
    if (type == "ForwardDynamics") inputs.push_back({"tau", z4});
    if (type == "InverseDynamics") inputs.push_back({"qdd", z4});
    const std::string what = compile_error(one_block(type, "scara", inputs, {}));
    EXPECT_TRUE(contains(what, "robot 'scara' has no inertial parameters")) << what;
    EXPECT_TRUE(contains(what, "dut")) << what;
    EXPECT_TRUE(contains(what, "robot")) << what;
    EXPECT_TRUE(contains(what, "mass")) << what;
  }
  // A robot whose joints all say mass 0 and no inertia is no better.
  Json robots = {{"ghost", {{"joints", Json::array({{{"type", "revolute"}, {"a", 1}, {"mass", 0}},
                                                     {{"type", "revolute"}, {"a", 1}, {"com", {-0.5, 0, 0}}}})}}}};
  const VectorXd z2 = vec({0, 0});
  const std::string what = compile_error(one_block("ManipulatorDynamics", "ghost", {{"q", z2}, {"qd", z2}}, {}, robots));
  EXPECT_TRUE(contains(what, "robot 'ghost' has no inertial parameters")) << what;
}

TEST(DynamicsBlocks, ADiagramsRobotWithANegativeMassIsRefusedNamingRobotJointAndField) {
  Json robots = {{"bad", {{"joints", Json::array({{{"type", "revolute"}, {"a", 1}, {"mass", 1}},
                                                   {{"type", "revolute"}, {"a", 1}, {"mass", -1}}})}}}};
  const VectorXd z2 = vec({0, 0});
  const std::string what = compile_error(one_block("InverseDynamics", "bad", {{"q", z2}, {"qd", z2}, {"qdd", z2}}, {}, robots));
  EXPECT_TRUE(contains(what, "robot 'bad', joint 2, field 'mass'")) << what;
  EXPECT_TRUE(contains(what, "negative")) << what;
}

TEST(DynamicsBlocks, RefuseInputsOfTheWrongSizeNamingTheJointCount) {
  const VectorXd z2 = vec({0, 0}), z3 = vec({0, 0, 0});
  std::string what = compile_error(one_block("ForwardDynamics", "planar2", {{"q", z2}, {"qd", z3}, {"tau", z2}}, {}));
  EXPECT_TRUE(contains(what, "qd is 3x1 but robot 'planar2' has 2 joints")) << what;
  EXPECT_TRUE(contains(what, "c_qd")) << what;  // names the source
  what = compile_error(one_block("InverseDynamics", "planar2", {{"q", z2}, {"qd", z2}, {"qdd", z3}}, {}));
  EXPECT_TRUE(contains(what, "qdd is 3x1 but robot 'planar2' has 2 joints")) << what;
  what = compile_error(one_block("ManipulatorDynamics", "arm4", {{"q", z3}, {"qd", VectorXd::Zero(4)}}, {}));
  EXPECT_TRUE(contains(what, "q is 3x1 but robot 'arm4' has 4 joints")) << what;
  what = compile_error(one_block("ForwardDynamics", "planar2", {{"q", z2}, {"qd", z2}, {"tau", z3}}, {}));
  EXPECT_TRUE(contains(what, "tau is 3x1 but robot 'planar2' has 2 joints")) << what;
  // A row instead of a column.
  Json d = one_block("ManipulatorDynamics", "planar2", {{"q", z2}}, {});
  d["blocks"].push_back({{"name", "row"}, {"type", "Constant"}, {"params", {{"value", Json::array({Json::array({0, 0})})}}}});
  d["links"].push_back({{"from", "row"}, {"to", "dut.qd"}});
  what = compile_error(d);
  EXPECT_TRUE(contains(what, "qd is 1x2 but robot 'planar2' has 2 joints")) << what;
}

TEST(ForwardDynamics, ASingularInertiaMatrixStopsTheRunNamingBlockStepAndTime) {
  // Link 1 massless, link 2 a point mass on joint 2's axis (com at frame 1's origin): joint 2
  // moves nothing, B22 = 0 at every q.
  Json robots = {{"stick", {{"gravity", {0, -9.81, 0}},
                            {"joints", Json::array({{{"type", "revolute"}, {"a", 1}},
                                                    {{"type", "revolute"}, {"a", 1}, {"mass", 2}, {"com", {-1, 0, 0}}}})}}}};
  Json d = one_block("ForwardDynamics", "stick", {{"q", vec({0.1, 0.2})}, {"qd", vec({0, 0})}, {"tau", vec({0, 0})}},
                     {"qdd"}, robots);
  d["simulation"]["t_start"] = 0.5;
  d["simulation"]["t_final"] = 0.5;
  blockrun::Simulator sim(compile_json(d));
  const blockrun::RunResult result = sim.run();
  ASSERT_FALSE(result.completed);
  ASSERT_TRUE(result.failure.has_value());
  const std::string what = result.failure->what();
  EXPECT_EQ(result.failure->kind(), blockrun::Error::Kind::RunFailed);
  EXPECT_TRUE(contains(what, "dut")) << what;
  EXPECT_TRUE(contains(what, "ForwardDynamics")) << what;
  EXPECT_TRUE(contains(what, "not positive definite")) << what;
  EXPECT_TRUE(contains(what, "robot 'stick'")) << what;
  EXPECT_TRUE(contains(what, "at step 0 (t = 0.5)")) << what;
  std::cout << "[ run failure ] " << what << "\n";
  // The other blocks do not need B^-1: InverseDynamics runs on the same arm.
  Json inv = one_block("InverseDynamics", "stick", {{"q", vec({0.1, 0.2})}, {"qd", vec({0, 0})}, {"qdd", vec({1, 0})}},
                       {"tau"}, robots);
  blockrun::Simulator ok(compile_json(inv));
  EXPECT_TRUE(ok.run().completed);
}

TEST(DynamicsBlocks, DescribeTheirEquations) {
  for (const std::string type : {"ManipulatorDynamics", "ForwardDynamics", "InverseDynamics"}) {
    const blockrun::BlockInfo& info = registry().get(type);
    EXPECT_EQ(info.family, "robotics");
    EXPECT_TRUE(contains(info.doc, "B(q)")) << type;
    ASSERT_EQ(info.params.size(), 1u);
    EXPECT_EQ(info.params[0].name, "robot");
  }
  EXPECT_TRUE(contains(registry().get("ForwardDynamics").doc, "qdd = B(q)^-1 (tau - h(q, qd))"));
  EXPECT_TRUE(contains(registry().get("InverseDynamics").doc, "tau = B(q) qdd + C(q, qd) qd + G(q)"));
}

// B(q) and h(q, qd) computed once for every dynamics block of a robot at the same q and qd: a
// second request at the same values, bit for bit, takes the numbers of the first.
TEST(SharedDynamics, ComputesBAndHOncePerQAndQdAndGivesTheLibrarysNumbers) {
  const auto model = std::make_shared<const blockrun::robot::Robot>(load_robot("planar2"));
  VectorXd q = vec({0.3, -0.7}), qd = vec({1.5, 0.0});
  const auto shared = blockrun::blocks::shared_dynamics(model, q.data(), qd.data());
  EXPECT_EQ(blockrun::blocks::shared_dynamics(model, q.data(), qd.data()), shared);  // same robot, same buffers
  VectorXd other = qd;
  EXPECT_NE(blockrun::blocks::shared_dynamics(model, q.data(), other.data()), shared);

  blockrun::robot::Dynamics library(*model);
  MatrixXd B(2, 2);
  VectorXd h(2);
  library.inertia_and_effects(q, qd, B, h);
  shared->at(q.data(), qd.data());
  shared->at(q.data(), qd.data());
  EXPECT_EQ(shared->computations(), 1);
  EXPECT_EQ(shared->B(), B);
  EXPECT_EQ(shared->h(), h);
  qd(1) = -0.0;  // equal as a number, not as bits: computed again
  shared->at(q.data(), qd.data());
  EXPECT_EQ(shared->computations(), 2);
  q(0) = 0.4;
  shared->at(q.data(), qd.data());
  EXPECT_EQ(shared->computations(), 3);
  library.inertia_and_effects(q, qd, B, h);
  EXPECT_EQ(shared->B(), B);
  EXPECT_EQ(shared->h(), h);
}

// A computed-torque controller's ManipulatorDynamics ("model", robot `controller`) and the
// plant's ForwardDynamics ("dut", robot `plant`) on the same q and qd, for one step: the logs of
// model.B, model.h and dut.qdd (each as a column of its values, row by row).
std::vector<VectorXd> controller_and_plant(const std::string& controller, const std::string& plant, const VectorXd& q,
                                           const VectorXd& qd, const VectorXd& tau, Json robots = nullptr) {
  Json d = one_block("ForwardDynamics", plant, {{"q", q}, {"qd", qd}, {"tau", tau}}, {"qdd"}, robots);
  d["blocks"].push_back({{"name", "model"}, {"type", "ManipulatorDynamics"}, {"params", {{"robot", controller}}}});
  d["blocks"].push_back({{"name", "log_B"}, {"type", "ToWorkspace"}});
  d["blocks"].push_back({{"name", "log_h"}, {"type", "ToWorkspace"}});
  d["links"].push_back({{"from", "c_q"}, {"to", "model.q"}});
  d["links"].push_back({{"from", "c_qd"}, {"to", "model.qd"}});
  d["links"].push_back({{"from", "model.B"}, {"to", "log_B"}});
  d["links"].push_back({{"from", "model.h"}, {"to", "log_h"}});
  blockrun::Simulator sim(compile_json(d));
  const blockrun::RunResult result = sim.run();
  if (result.failure) throw *result.failure;
  std::vector<VectorXd> logs;
  for (const char* name : {"log_B", "log_h", "log_qdd"}) {
    const MatrixXd log = sim.log(name);
    logs.push_back(log.row(0).tail(log.cols() - 1).transpose());
  }
  return logs;
}

// The controller's B and h are the library's (shared with the plant when the robot is the same,
// the plant's own otherwise), and the plant's qdd is Eigen's LLT solve with them bit for bit: on
// one and two joints ForwardDynamics solves in plain arithmetic, the same operations in the
// same order; on four, with LLT itself.
TEST(ForwardDynamics, NextToAManipulatorDynamicsGivesTheLibrarysNumbersBitForBit) {
  std::vector<std::pair<VectorXd, VectorXd>> states = planar2_states();
  states.push_back({vec({0.0, -0.0}), vec({-0.0, 0.0})});
  for (const std::string controller : {"planar2", "planar2_heavy"}) {
    blockrun::robot::Dynamics model(load_robot(controller)), plant(load_robot("planar2"));
    for (const auto& [q, qd] : states) {
      MatrixXd B(2, 2), B_plant(2, 2);
      VectorXd h(2), h_plant(2);
      model.inertia_and_effects(q, qd, B, h);
      plant.inertia_and_effects(q, qd, B_plant, h_plant);
      // tau - h with zeros (and a -0) in it as well: the solves skip a division by a zero.
      for (const VectorXd& tau : {vec({12.0, -4.5}), VectorXd(h_plant), vec({h_plant(0), -3.0}), vec({2.5, h_plant(1)})}) {
        const auto logs = controller_and_plant(controller, "planar2", q, qd, tau);
        VectorXd qdd = tau - h_plant;
        Eigen::LLT<MatrixXd>(B_plant).solveInPlace(qdd);
        EXPECT_EQ(logs[0], Eigen::Map<const VectorXd>(MatrixXd(B.transpose()).data(), 4)) << controller;
        EXPECT_EQ(logs[1], h) << controller;
        for (int i = 0; i < 2; ++i)
          EXPECT_EQ(std::bit_cast<std::uint64_t>(logs[2](i)), std::bit_cast<std::uint64_t>(qdd(i)))
              << controller << " q = " << q.transpose() << " tau = " << tau.transpose() << ": " << logs[2].transpose()
              << " vs " << qdd.transpose();
      }
    }
  }
  // One joint (a rod about z, gravity along -y), and four (arm4, through LLT).
  Json robots = {{"rod", {{"gravity", {0, -9.81, 0}},
                          {"joints", Json::array({{{"type", "revolute"}, {"a", 1}, {"mass", 2}, {"com", {-0.5, 0, 0}}}})}}}};
  for (const VectorXd& tau : {vec({3.0}), vec({0.0})}) {
    const auto logs = controller_and_plant("rod", "rod", vec({0.4}), vec({-1.2}), tau, robots);
    VectorXd qdd = tau - logs[1];
    Eigen::LLT<MatrixXd>(MatrixXd(logs[0].reshaped(1, 1))).solveInPlace(qdd);
    EXPECT_EQ(logs[2], qdd);
  }
  const VectorXd q4 = vec({-0.2, 0.6, -1.0, 0.9}), qd4 = vec({1.1, -0.3, 0.5, 0.8}), tau4 = vec({5, -2, 1, 0.5});
  const auto logs = controller_and_plant("arm4", "arm4", q4, qd4, tau4);
  MatrixXd B4 = logs[0].reshaped(4, 4).transpose();
  VectorXd qdd4 = tau4 - logs[1];
  Eigen::LLT<MatrixXd>(B4).solveInPlace(qdd4);
  EXPECT_EQ(logs[2], qdd4);
}
}  // namespace
}  // namespace dynamics_blocks_test
