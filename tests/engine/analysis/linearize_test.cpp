// blockrun linearize and trim's library (docs/diagram-format.md#linearization-and-trim): linear
// diagrams recovered exactly (frequency responses against the closed-loop formulas), a
// Saturation in each of its modes, trims against hand-worked equilibria, and the refusals.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>

#include "engine/analysis/linearize.hpp"
#include "engine/analysis/trim.hpp"
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

using Complex = std::complex<double>;
using ComplexMatrix = Eigen::MatrixXcd;

std::unique_ptr<PointModel> point_model(const std::string& json, const std::vector<std::string>& inputs,
                                        const std::vector<std::string>& outputs, const OperatingPointChoice& point = {},
                                        const CompileOptions& options = {}) {
  static std::vector<std::shared_ptr<const Diagram>> kept;  // the model outlives its diagram's text
  kept.push_back(load_diagram_text(json, "test.json", test_registry()));
  return std::make_unique<PointModel>(*kept.back(), test_registry(), options, inputs, outputs, point);
}

// C (sI - A)^-1 B + D.
ComplexMatrix response(const LinearModel& m, Complex s) {
  const auto n = m.A.rows();
  const ComplexMatrix sI_A = s * ComplexMatrix::Identity(n, n) - m.A.cast<Complex>();
  return m.C.cast<Complex>() * sI_A.partialPivLu().solve(m.B.cast<Complex>()) + m.D.cast<Complex>();
}

std::string refusal(const std::string& json, const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  try {
    point_model(json, inputs, outputs);
  } catch (const Error& e) {
    return e.what();
  }
  return "not refused";
}

const Complex kFrequencies[] = {{0, 0}, {0, 1}, {0.5, 2}, {0, 10}, {-0.3, 0.7}};

// r -> e = r - y -> K = 2 -> G(s) = 1/(s^2 + 3s + 2) -> y: T(s) = 2/(s^2 + 3s + 4).
TEST(Linearize, ATransferFunctionInFeedbackIsTheClosedLoop) {
  const std::string json = diagram(
      R"({"name": "r", "type": "Constant", "params": {"value": 1}},
         {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "K", "type": "Gain", "params": {"gain": 2}},
         {"name": "plant", "type": "TransferFunction", "params": {"numerator": [1], "denominator": [1, 3, 2]}})",
      R"({"from": "r", "to": "e.in1"}, {"from": "e", "to": "K"}, {"from": "K", "to": "plant"},
         {"from": "plant", "to": "e.in2"})",
      R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  auto model = point_model(json, {"r"}, {"plant.y"});
  const LinearModel lin = linearize(*model);
  ASSERT_EQ(lin.A.rows(), 2);
  EXPECT_EQ(lin.inputs, (std::vector<std::string>{"r.out[1]"}));
  EXPECT_EQ(lin.outputs, (std::vector<std::string>{"plant.y[1]"}));
  EXPECT_EQ(lin.states, (std::vector<std::string>{"plant[1]", "plant[2]"}));
  for (const Complex s : kFrequencies) {
    const Complex expected = 2.0 / (s * s + 3.0 * s + 4.0);
    EXPECT_NEAR(std::abs(response(lin, s)(0, 0) - expected), 0, 1e-10 * std::abs(expected)) << "s = " << s;
  }
}

// u -> e = u - y -> 3 -> plant (x' = A x + B v, y = C x, 2 inputs, 2 outputs) -> y:
// T(s) = C (sI - (A - 3BC))^-1 3B.
TEST(Linearize, AMimoStateSpaceInFeedbackIsTheClosedLoop) {
  const std::string json = diagram(
      R"({"name": "u", "type": "Constant", "params": {"value": [[1], [2]]}},
         {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "K", "type": "Gain", "params": {"gain": 3}},
         {"name": "plant", "type": "StateSpace", "params": {"A": [[0, 1, 0], [-2, -1, 0.5], [0, 0.3, -4]],
            "B": [[0, 1], [1, 0], [0.5, 2]], "C": [[1, 0, 0], [0, 0.2, 1]], "initial": [0.1, -0.2, 0.3]}})",
      R"({"from": "u", "to": "e.in1"}, {"from": "e", "to": "K"}, {"from": "K", "to": "plant"},
         {"from": "plant", "to": "e.in2"})",
      R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  auto model = point_model(json, {"u"}, {"plant"});
  const LinearModel lin = linearize(*model);
  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3);
  A << 0, 1, 0, -2, -1, 0.5, 0, 0.3, -4;
  B << 0, 1, 1, 0, 0.5, 2;
  C << 1, 0, 0, 0, 0.2, 1;
  const Eigen::MatrixXd Acl = A - 3 * B * C, Bcl = 3 * B;
  EXPECT_LT((lin.A - Acl).norm(), 1e-10 * Acl.norm());
  EXPECT_LT((lin.B - Bcl).norm(), 1e-10 * Bcl.norm());
  EXPECT_LT((lin.C - C).norm(), 1e-10 * C.norm());
  EXPECT_LT(lin.D.norm(), 1e-10);
  for (const Complex s : kFrequencies) {
    const ComplexMatrix expected =
        C.cast<Complex>() * (s * ComplexMatrix::Identity(3, 3) - Acl.cast<Complex>()).partialPivLu().solve(Bcl.cast<Complex>());
    EXPECT_LT((response(lin, s) - expected).norm(), 1e-10 * expected.norm()) << "s = " << s;
  }
  EXPECT_EQ(lin.inputs, (std::vector<std::string>{"u.out[1]", "u.out[2]"}));
}

// In its limits a Saturation passes small changes (gain 1), on either side it holds them (0).
TEST(Linearize, ASaturationInEachOfItsModes) {
  for (const auto& [value, gain] : std::vector<std::pair<double, double>>{{0.5, 1}, {2, 0}, {-3, 0}}) {
    const std::string json = diagram(
        R"({"name": "c", "type": "Constant", "params": {"value": )" + number_text(value) + R"(}},
           {"name": "sat", "type": "Saturation", "params": {"lower": -1, "upper": 1}})",
        R"({"from": "c", "to": "sat"})");
    auto model = point_model(json, {"c"}, {"sat"});
    const LinearModel lin = linearize(*model);
    ASSERT_EQ(lin.D.rows(), 1);
    EXPECT_EQ(lin.A.size(), 0);
    EXPECT_NEAR(lin.D(0, 0), gain, 1e-12) << "c = " << value;
  }
}

// Discrete models (docs/diagram-format.md#linearization-and-trim): r -> e = r - y -> K = 0.8 ->
// G(z) = (0.5 z + 0.2) / (z^2 - 1.2 z + 0.5), T = 0.05 on a grid of dt = 0.01 -> y. The
// DiscreteTransferFunction's state is [u_{k-1}, u_{k-2}, y_{k-1}, y_{k-2}], y_k = c x with
// c = [0.5, 0.2, 1.2, -0.5], its input u_k = K (r + du - y_k): A's rows -K c, e1, c, e3, B = [K 0 0 0]',
// C = c, D = 0, and T(z) = K (0.5 z + 0.2) / (z^2 - 1.2 z + 0.5 + K (0.5 z + 0.2)).
std::string discrete_loop() {
  return diagram(
      R"({"name": "r", "type": "Constant", "params": {"value": 1}},
         {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "K", "type": "Gain", "params": {"gain": 0.8}},
         {"name": "plant", "type": "DiscreteTransferFunction", "params": {"numerator": [0.5, 0.2], "denominator": [1, -1.2, 0.5]},
          "sample_time": 0.05})",
      R"({"from": "r", "to": "e.in1"}, {"from": "e", "to": "K"}, {"from": "K", "to": "plant"},
         {"from": "plant", "to": "e.in2"})",
      R"({"dt": 0.01, "t_final": 1})");
}

TEST(Linearize, ADiscreteTransferFunctionInFeedbackIsTheClosedLoop) {
  const double K = 0.8, T = 0.05;
  Eigen::RowVector4d c(0.5, 0.2, 1.2, -0.5);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.row(0) = -K * c;
  A(1, 0) = 1;
  A.row(2) = c;
  A(3, 2) = 1;
  const Eigen::Vector4d B(K, 0, 0, 0);
  // At the initial states and at t = 0.5, a hit, where the states are the run's (the model alike).
  for (const double at : {0.0, 0.5}) {
    OperatingPointChoice point;
    if (at > 0) point.at = at;
    auto model = point_model(discrete_loop(), {"r"}, {"plant.y"}, point);
    const LinearModel lin = linearize(*model);
    EXPECT_EQ(lin.sample_time, T);
    EXPECT_EQ(lin.t, at);
    EXPECT_EQ(lin.states, (std::vector<std::string>{"plant[1]", "plant[2]", "plant[3]", "plant[4]"}));
    ASSERT_EQ(lin.A.rows(), 4);
    ASSERT_EQ(lin.B.cols(), 1);
    EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-10) << lin.A;
    EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-10) << lin.B;
    EXPECT_LT((lin.C - c).cwiseAbs().maxCoeff(), 1e-10) << lin.C;
    EXPECT_LT(lin.D.cwiseAbs().maxCoeff(), 1e-10) << lin.D;
    double worst = 0;
    for (const double w : {0.0, 1.0, 5.0, 20.0, 60.0}) {
      const Complex z = std::exp(Complex(0, w * T));
      const Complex expected = K * (0.5 * z + 0.2) / (z * z - 1.2 * z + 0.5 + K * (0.5 * z + 0.2));
      worst = std::max(worst, std::abs(response(lin, z)(0, 0) - expected) / std::abs(expected));
    }
    EXPECT_LT(worst, 1e-10) << "at t = " << at;
    if (at > 0) EXPECT_NE(model->x0().norm(), 0);  // the run moved the states there
  }
}

// u -> e = u - 0.5 d -> i (DiscreteIntegrator, trapezoidal, K = 2, T = 0.05: h = K T / 2 = 0.05)
// -> d (UnitDelay): y_i = x_i + h e, x_i' = y_i + h e, x_d' = y_i, so with [x_i, x_d] and v the
// input: A = [1 -0.05; 1 -0.025], B = [0.1; 0.05], C (d, i) = [0 1; 1 -0.025], D = [0; 0.05], to
// the rounding of central differences (about eps |x| / h = 1e-11 here).
TEST(Linearize, AUnitDelayAndADiscreteIntegratorInALoop) {
  const std::string json = diagram(
      R"({"name": "u", "type": "Constant", "params": {"value": 0}},
         {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "i", "type": "DiscreteIntegrator", "params": {"gain": 2, "method": "trapezoidal", "initial": 0.3}, "sample_time": 0.05},
         {"name": "d", "type": "UnitDelay", "sample_time": 0.05},
         {"name": "fb", "type": "Gain", "params": {"gain": 0.5}})",
      R"({"from": "u", "to": "e.in1"}, {"from": "e", "to": "i"}, {"from": "i", "to": "d"}, {"from": "d", "to": "fb"},
         {"from": "fb", "to": "e.in2"})",
      R"({"dt": 0.01, "t_final": 1})");
  auto model = point_model(json, {"u"}, {"d", "i"});
  const LinearModel lin = linearize(*model);
  ASSERT_EQ(lin.states.size(), 2u);
  const int xi = lin.states[0] == "i[1]" ? 0 : 1, xd = 1 - xi;
  EXPECT_EQ(lin.states[static_cast<std::size_t>(xd)], "d[1]");
  Eigen::Matrix2d A;
  A << 1, -0.05, 1, -0.025;
  const Eigen::Vector2d B(0.1, 0.05);
  Eigen::Matrix2d C;
  C << 0, 1, 1, -0.025;
  const Eigen::Vector2d D(0, 0.05);
  const auto at = [&](const Eigen::MatrixXd& M, int row, int col) { return M(row, col); };
  const int order[2] = {xi, xd};
  for (int r = 0; r < 2; ++r) {
    for (int q = 0; q < 2; ++q) {
      EXPECT_NEAR(at(lin.A, order[r], order[q]), A(r, q), 1e-10) << "A(" << r << ", " << q << ")";
      EXPECT_NEAR(at(lin.C, r, order[q]), C(r, q), 1e-10) << "C(" << r << ", " << q << ")";
    }
    EXPECT_NEAR(lin.B(order[r], 0), B(r), 1e-10);
    EXPECT_NEAR(lin.D(r, 0), D(r), 1e-10);
  }
  EXPECT_EQ(lin.sample_time, 0.05);
  EXPECT_EQ(model->x0()(xi), 0.3);
  EXPECT_EQ(lin.outputs, (std::vector<std::string>{"d.out[1]", "i.out[1]"}));
}

TEST(Linearize, AnOperatingPointBetweenTheDiscreteHitsIsRefused) {
  OperatingPointChoice point;
  point.at = 0.12;
  try {
    point_model(discrete_loop(), {"r"}, {"plant.y"}, point);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the operating point t = 0.12 is not a sample hit of the discrete states ('plant' "
                                         "(DiscreteTransferFunction) every 0.05 s)"),
              std::string::npos)
        << e.what();
    EXPECT_NE(e.hint().find("t = 0.1 or 0.15"), std::string::npos) << e.hint();
  }
}

TEST(Linearize, DiscreteStatesOfTwoPeriodsAreRefusedNamingBoth) {
  const std::string json = diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}},
                                      {"name": "d1", "type": "UnitDelay", "sample_time": 0.05},
                                      {"name": "d2", "type": "UnitDelay", "sample_time": 0.1})",
                                   R"({"from": "c", "to": "d1"}, {"from": "d1", "to": "d2"})", R"({"dt": 0.01, "t_final": 1})");
  const std::string message = refusal(json, {"c"}, {"d2"});
  EXPECT_NE(message.find("the diagram's discrete blocks have different sample times: 'd1' (UnitDelay) every 0.05 s and 'd2' "
                         "(UnitDelay) every 0.1 s, and a discrete linear model has one"),
            std::string::npos)
      << message;
}

// Trim finds x' = 0: a discrete diagram is refused, saying so.
TEST(Trim, ADiscreteDiagramIsRefused) {
  auto model = point_model(discrete_loop(), {"r"}, {});
  try {
    trim(*model, {});
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the diagram's states are discrete ('plant', every 0.05 s)"), std::string::npos) << e.what();
  }
}

// x' = u - x^3 (Integrator x, Product x*x*x), u an input point on the Constant u = 0.
std::string cubic(double x0) {
  return diagram(R"({"name": "u", "type": "Constant", "params": {"value": 0}},
                    {"name": "cube", "type": "Product", "params": {"ops": "***"}},
                    {"name": "dx", "type": "Sum", "params": {"signs": "+-"}},
                    {"name": "x", "type": "Integrator", "params": {"initial": )" + number_text(x0) + R"(}})",
                 R"({"from": "u", "to": "dx.in1"}, {"from": "cube", "to": "dx.in2"}, {"from": "dx", "to": "x"},
                    {"from": "x", "to": ["cube.in1", "cube.in2", "cube.in3"]})",
                 R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
}

TEST(Trim, TheCubicHeldAtOnePointFiveTakesItsCube) {
  auto model = point_model(cubic(0), {"u"}, {});
  TrimRequest request;
  request.fixed = {{"x", {1.5}}};
  const TrimResult r = trim(*model, request);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.unknowns, 1);
  EXPECT_EQ(r.equations, 1);
  EXPECT_NEAR(r.u(0), 3.375, 1e-10);
  EXPECT_NEAR(r.x(0), 1.5, 0);
  EXPECT_LE(r.largest_derivative, 1e-9);
  const Json op = operating_point_json(*model, r);
  EXPECT_EQ(op["blockrun_op"], 1);
  EXPECT_EQ(op["states"]["x"][0].get<double>(), 1.5);
  EXPECT_NEAR(op["inputs"]["u.out"][0].get<double>(), 3.375, 1e-10);
}

// u = 125 is 125 away from the start u = 0: more than five of KINSOL's default longest steps
// (1000 |z0|, 1 when z0 = 0), after which it used to stop at u = 5.
TEST(Trim, AFreeInputFarFromItsStartIsReached) {
  auto model = point_model(cubic(0), {"u"}, {});
  TrimRequest request;
  request.fixed = {{"x", {5}}};
  const TrimResult r = trim(*model, request);
  EXPECT_TRUE(r.converged) << r.u(0);
  EXPECT_NEAR(r.u(0), 125, 1e-10 * 125);
}

TEST(Trim, TheCubicWithATargetOutputIsSquareToo) {
  auto model = point_model(cubic(1), {"u"}, {"x"});
  TrimRequest request;
  request.targets = {{1.5}};
  const TrimResult r = trim(*model, request);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.method, "Newton (KINSOL, line search)");
  EXPECT_NEAR(r.x(0), 1.5, 1e-10);
  EXPECT_NEAR(r.u(0), 3.375, 1e-10);
}

// x' = u - x from x = 1, u = 0: two unknowns, one equation; the point of u = x nearest (1, 0)
// is (0.5, 0.5).
TEST(Trim, MoreUnknownsThanEquationsIsTheLeastSquaresPointNearestTheStart) {
  const std::string json = diagram(R"({"name": "u", "type": "Constant", "params": {"value": 0}},
                                      {"name": "dx", "type": "Sum", "params": {"signs": "+-"}},
                                      {"name": "x", "type": "Integrator", "params": {"initial": 1}})",
                                   R"({"from": "u", "to": "dx.in1"}, {"from": "dx", "to": "x"}, {"from": "x", "to": "dx.in2"})",
                                   R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  auto model = point_model(json, {"u"}, {});
  const TrimResult r = trim(*model, {});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.unknowns, 2);
  EXPECT_EQ(r.equations, 1);
  EXPECT_NEAR(r.x(0), 0.5, 1e-12);
  EXPECT_NEAR(r.u(0), 0.5, 1e-12);
}

TEST(Trim, FewerUnknownsThanEquationsIsRefusedWithTheCounts) {
  auto model = point_model(cubic(0), {}, {"x"});
  TrimRequest request;
  request.targets = {{1.5}};
  request.fixed = {{"x", {1.5}}};
  try {
    trim(*model, request);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more equations (2: 1 x' = 0 and 1 targets) than unknowns (0: 0 states not fixed "
                                         "and 0 free inputs)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Trim, AnEquilibriumThatCannotBeReachedNamesTheEquationsLeft) {
  // x' = 1 whatever x is: nothing to choose makes it 0.
  const std::string json = diagram(R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                                      {"name": "x", "type": "Integrator"})",
                                   R"({"from": "one", "to": "x"})", R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  auto model = point_model(json, {}, {});
  const TrimResult r = trim(*model, {});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.remaining, (std::vector<std::string>{"x' of x[1] = 1"}));
}

TEST(Linearize, AnUnknownPointIsRefusedWithTheNearName) {
  const std::string json = cubic(0);
  EXPECT_NE(refusal(json, {"cub"}, {"x"}).find("--input: no block 'cub' with an output in the diagram (did you mean 'cube'?)"),
            std::string::npos)
      << refusal(json, {"cub"}, {"x"});
  EXPECT_NE(refusal(json, {"u"}, {"x.outt"}).find("--output: 'x' (Integrator) has no output 'outt' (did you mean 'out'?)"),
            std::string::npos)
      << refusal(json, {"u"}, {"x.outt"});
  EXPECT_NE(refusal(json, {"u.ot"}, {"x"}).find("'u' (Constant) has no output 'ot'"), std::string::npos);
}

TEST(Linearize, DiscreteStatesBesideContinuousOnesAreRefusedNamingOneOfEach) {
  const std::string json = diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}},
                                      {"name": "d", "type": "UnitDelay"},
                                      {"name": "x", "type": "Integrator"})",
                                   R"({"from": "c", "to": "d"}, {"from": "d", "to": "x"})",
                                   R"({"dt": 0.1, "t_final": 1, "solver": "ode45"})");
  const std::string message = refusal(json, {"c"}, {"x"});
  EXPECT_NE(message.find("the diagram mixes continuous states ('x' (Integrator)) and discrete states ('d' (UnitDelay))"),
            std::string::npos)
      << message;
}

// The operating point at a grid time: x' = -x from 1 reaches e^-1 at t = 1, where
// y = x^3 has the slope 3 e^-2; the evaluations leave the run as it was.
TEST(Linearize, AtAGridTimeTheStatesAreTheRunsThere) {
  const std::string json = diagram(R"({"name": "k", "type": "Gain", "params": {"gain": -1}},
                                      {"name": "x", "type": "Integrator", "params": {"initial": 1}},
                                      {"name": "cube", "type": "Product", "params": {"ops": "***"}})",
                                   R"({"from": "x", "to": ["k", "cube.in1", "cube.in2", "cube.in3"]}, {"from": "k", "to": "x"})",
                                   R"({"dt": 0.1, "t_final": 2, "solver": "ode45", "rtol": 1e-10, "atol": 1e-12})");
  OperatingPointChoice at;
  at.at = 1.0;
  auto model = point_model(json, {"k"}, {"cube"}, at);
  EXPECT_EQ(model->t(), 1.0);
  EXPECT_NEAR(model->x0()(0), std::exp(-1.0), 1e-9);
  const double x = model->x0()(0);
  const LinearModel lin = linearize(*model);
  EXPECT_NEAR(lin.A(0, 0), -1, 1e-10);
  EXPECT_NEAR(lin.B(0, 0), 1, 1e-10);
  EXPECT_NEAR(lin.C(0, 0), 3 * x * x, 1e-9);
  EXPECT_NEAR(lin.D(0, 0), 0, 1e-12);
  EXPECT_EQ(model->simulator().program().continuous_state()[0], x);
}

}  // namespace
}  // namespace blockrun::testing
