// DiscreteTransferFunction: the format's difference equation by hand, against a DiscreteStateSpace
// of the same system (two independent implementations: a recursion on past inputs and outputs,
// and a state-space realisation), the feedthrough rule and the refusals.
#include "blocks/discrete/discrete_transfer_function.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocks/common/linear_system.hpp"
#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::scalar;
// The outputs for the inputs `u`, one hit each.
std::vector<double> dtf_respond(const Json& params, const std::vector<double>& u, const std::string& type = "DiscreteTransferFunction") {
  BlockHarness h(standard_registry(), type, params, {{1, 1}});
  std::vector<double> y;
  for (double x : u) {
    h.set_input(0, scalar(x));
    y.push_back(h.step()(0, 0));
  }
  return y;
}
std::string dtf_refusal(const Json& params, Size input = {1, 1}) {
  try {
    BlockHarness h(standard_registry(), "DiscreteTransferFunction", params, {input});
  } catch (const Error& e) {
    return (e.where().parameter.empty() ? "port " + e.where().port : e.where().parameter) + ": " + e.message();
  }
  return "accepted";
}
// A fixed input sequence that is not smooth: a step, an impulse, a ramp and a sine.
std::vector<double> test_input(int n) {
  std::vector<double> u;
  for (int k = 0; k < n; ++k) u.push_back((k >= 3 ? 1.0 : 0.0) + (k == 10 ? 5.0 : 0.0) + 0.01 * k + std::sin(0.7 * k));
  return u;
}
}  // namespace

TEST(DiscreteTransferFunction, FirstOrderLagStepByHand) {
  // 0.5/(z - 0.5): y_k = 0.5 y_{k-1} + 0.5 u_{k-1}. Unit step: 0, 0.5, 0.75, 0.875, 0.9375.
  BlockHarness h(standard_registry(), "DiscreteTransferFunction", {{"numerator", 0.5}, {"denominator", {1, -0.5}}}, {{1, 1}});
  EXPECT_FALSE(h.block().input_port(0).feedthrough);  // b_0 = 0 once padded
  EXPECT_TRUE(h.block().has_state());
  EXPECT_EQ(h.out()(0, 0), 0);  // y zero before the first hit
  h.set_input(0, scalar(1));
  for (double y : {0.0, 0.5, 0.75, 0.875, 0.9375}) EXPECT_DOUBLE_EQ(h.step()(0, 0), y);
}

TEST(DiscreteTransferFunction, BiproperIsFeedthroughAndDividesByA0) {
  // (z + 1)/(2z - 1): 2 y_k - y_{k-1} = u_k + u_{k-1}. u = 1, 1, 1, 0: y = 0.5, 1.25, 1.625, 1.3125.
  BlockHarness h(standard_registry(), "DiscreteTransferFunction", {{"numerator", {1, 1}}, {"denominator", {2, -1}}}, {{1, 1}});
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  const double u[] = {1, 1, 1, 0}, y[] = {0.5, 1.25, 1.625, 1.3125};
  for (int k = 0; k < 4; ++k) {
    h.set_input(0, scalar(u[k]));
    EXPECT_DOUBLE_EQ(h.step()(0, 0), y[k]) << k;
  }
}

TEST(DiscreteTransferFunction, SecondOrderImpulseResponseByHand) {
  // (z + 0.5)/(z^2 - 1.5z + 0.7): y_k = 1.5 y_{k-1} - 0.7 y_{k-2} + u_{k-1} + 0.5 u_{k-2}.
  // Impulse: y_0 = 0, y_1 = 1, y_2 = 1.5 + 0.5 = 2, y_3 = 3 - 0.7 = 2.3, y_4 = 3.45 - 1.4 = 2.05.
  const auto y = dtf_respond({{"numerator", {1, 0.5}}, {"denominator", {1, -1.5, 0.7}}}, {1, 0, 0, 0, 0});
  const double expected[] = {0, 1, 2, 2.3, 2.05};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(y[k], expected[k], 1e-15) << k;
}

TEST(DiscreteTransferFunction, ADegreeZeroDenominatorIsAGain) {
  const auto y = dtf_respond({{"numerator", 3}, {"denominator", 2}}, {1, -2, 4});
  EXPECT_EQ(y, (std::vector<double>{1.5, -3, 6}));
  // and the numerator's leading zeros change nothing: [0, 0, 1]/[1, -0.5] is 1/(z - 0.5)
  EXPECT_EQ(dtf_respond({{"numerator", {0, 0, 1}}, {"denominator", {1, -0.5}}}, {1, 1, 1}),
            dtf_respond({{"numerator", 1}, {"denominator", {1, -0.5}}}, {1, 1, 1}));
}

TEST(DiscreteTransferFunction, EqualsADiscreteStateSpaceOfTheSameSystemStepByStep) {
  // H(z) = (2z^3 - 0.4z^2 + 0.3z + 0.1) / (2z^3 - 1.2z^2 + 0.5z - 0.1), biproper, third order,
  // against its controllable canonical form written out by hand (a = den/2):
  //   A = [[0.6, -0.25, 0.05], [1, 0, 0], [0, 1, 0]], B = e1, D = b0 = 1,
  //   C_i = b_i - a_i b_0 = [-0.2 + 0.6, 0.15 - 0.25, 0.05 + 0.05] = [0.4, -0.1, 0.1].
  const Json tf = {{"numerator", {2, -0.4, 0.3, 0.1}}, {"denominator", {2, -1.2, 0.5, -0.1}}};
  const Json ss = {{"A", {{0.6, -0.25, 0.05}, {1, 0, 0}, {0, 1, 0}}}, {"B", {1, 0, 0}}, {"C", {{0.4, -0.1, 0.1}}}, {"D", 1}};
  const auto u = test_input(200);
  const auto y_tf = dtf_respond(tf, u);
  const auto y_ss = dtf_respond(ss, u, "DiscreteStateSpace");
  double largest = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    EXPECT_NEAR(y_tf[k], y_ss[k], 1e-12 * (1 + std::abs(y_ss[k]))) << "k = " << k;
    largest = std::max(largest, std::abs(y_ss[k]));
  }
  EXPECT_GT(largest, 1.0);  // it responded
  // A strictly proper one (b_0 = 0) against the shared realisation helper.
  const Json lag = {{"numerator", {0.3, -0.1}}, {"denominator", {1, -0.9, 0.2}}};
  Params params("tf", "DiscreteTransferFunction", {});
  params.set("numerator", Eigen::MatrixXd(Eigen::Vector2d(0.3, -0.1)), true, {});
  params.set("denominator", Eigen::MatrixXd(Eigen::Vector3d(1, -0.9, 0.2)), true, {});
  const blocks::LinearSystem r =
      blocks::LinearSystem::controllable_canonical(blocks::TransferFunctionCoefficients::from_params(params, "z"));
  EXPECT_EQ(r.D(0, 0), 0);
  EXPECT_FALSE(r.feedthrough());
  const auto to_json = [](const Eigen::MatrixXd& m) {
    Json rows = Json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      Json row = Json::array();
      for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
      rows.push_back(row);
    }
    return rows;
  };
  const auto y_lag = dtf_respond(lag, u);
  const auto y_real = dtf_respond({{"A", to_json(r.A)}, {"B", to_json(r.B)}, {"C", to_json(r.C)}, {"D", to_json(r.D)}}, u,
                              "DiscreteStateSpace");
  for (std::size_t k = 0; k < u.size(); ++k) EXPECT_NEAR(y_lag[k], y_real[k], 1e-12 * (1 + std::abs(y_real[k]))) << k;
}

TEST(DiscreteTransferFunction, BadCoefficientsAreRefusedAtTheParameter) {
  std::string m = dtf_refusal({{"numerator", 1}, {"denominator", {0, 1, 2}}});
  EXPECT_EQ(m.rfind("denominator: starts with 0", 0), 0u) << m;
  m = dtf_refusal({{"numerator", {1, 2, 3}}, {"denominator", {1, 2}}});
  EXPECT_EQ(m.rfind("numerator: has degree 2, above the denominator's 1: the transfer function is not proper", 0), 0u) << m;
  EXPECT_EQ(dtf_refusal({{"numerator", {0, 1, 2}}, {"denominator", {1, 2}}}), "accepted");
  m = dtf_refusal({{"numerator", Json::array()}, {"denominator", {1, 2}}});
  EXPECT_EQ(m.rfind("numerator: ", 0), 0u) << m;  // refused as empty, here or while resolving
  m = dtf_refusal({{"denominator", {1, 2}}});
  EXPECT_NE(m.find("numerator"), std::string::npos) << m;
  m = dtf_refusal({{"numerator", 1}, {"denominator", {1, 2}}}, {2, 1});
  EXPECT_EQ(m.rfind("port u: is 2x1 but a DiscreteTransferFunction is SISO", 0), 0u) << m;
}
