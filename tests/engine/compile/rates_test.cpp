// Multi-rate (docs/diagram-format.md#3-time-and-execution-order): hits counted in whole steps with offsets, outputs held between hits,
// initial outputs before the first hit, a Subsystem's sample_time inherited inside.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

const char* const kSim = R"({"dt": 0.01, "t_final": 0.1})";

TEST(SampleTime, OffsetHitsAtOneFourSeven) {
  // A Clock at [0.03, 0.01] outputs t_k at k = 1, 4, 7, 10 and holds between; before its first
  // hit (k = 0) a block without state outputs zeros. A base-rate sink sees every step.
  Simulator sim(compile_text(diagram(
      R"({"name": "clk", "type": "Clock", "sample_time": [0.03, 0.01]}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "clk", "to": "log"})", kSim)));
  EXPECT_EQ(sim.program().find("clk")->period_steps, 3);
  EXPECT_EQ(sim.program().find("clk")->offset_steps, 1);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 11);
  // The step of the last hit at or before k (-1: none yet).
  const int last_hit[11] = {-1, 1, 1, 1, 4, 4, 4, 7, 7, 7, 10};
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(m(k, 0), k * 0.01) << "k = " << k;
    EXPECT_EQ(m(k, 1), last_hit[k] < 0 ? 0.0 : last_hit[k] * 0.01) << "k = " << k;
  }
}

TEST(SampleTime, SlowSinkLogsOnlyItsHits) {
  Simulator sim(compile_text(diagram(
      R"({"name": "clk", "type": "Clock"}, {"name": "log", "type": "ToWorkspace", "sample_time": [0.03, 0.01]})",
      R"({"from": "clk", "to": "log"})", kSim)));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 4);  // k = 1, 4, 7, 10
  const int ks[4] = {1, 4, 7, 10};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(m(i, 0), ks[i] * 0.01);
    EXPECT_EQ(m(i, 1), ks[i] * 0.01);
  }
}

TEST(SampleTime, SlowSinkWithDecimation) {
  // Hits k = 0, 2, 4, 6, 8, 10; decimation 2 records every 2nd hit: k = 0, 4, 8.
  Simulator sim(compile_text(diagram(
      R"({"name": "clk", "type": "Clock"},
         {"name": "log", "type": "ToWorkspace", "sample_time": 0.02, "params": {"decimation": 2}})",
      R"({"from": "clk", "to": "log"})", kSim)));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 3);
  EXPECT_EQ(m(0, 0), 0.0);
  EXPECT_EQ(m(1, 0), 4 * 0.01);
  EXPECT_EQ(m(2, 0), 8 * 0.01);
}

TEST(SampleTime, BeforeFirstHitStatefulShowsInitialStateOthersZero) {
  Simulator sim(compile_text(diagram(
      R"({"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "d", "type": "UnitDelay", "params": {"initial": 5}, "sample_time": [0.03, 0.02]},
         {"name": "g", "type": "Gain", "params": {"gain": 2}, "sample_time": [0.03, 0.02]},
         {"name": "dlog", "type": "ToWorkspace"}, {"name": "glog", "type": "ToWorkspace"})",
      R"({"from": "one", "to": ["d", "g"]}, {"from": "d", "to": "dlog"}, {"from": "g", "to": "glog"})", kSim)));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd d = sim.log("dlog"), g = sim.log("glog");
  // Hits at k = 2, 5, 8. The delay: 5 before and at its first hit, then 1 from k = 5 on.
  const double d_expected[11] = {5, 5, 5, 5, 5, 1, 1, 1, 1, 1, 1};
  // The gain: zeros before its first hit, 2 from k = 2 on (held between hits).
  const double g_expected[11] = {0, 0, 2, 2, 2, 2, 2, 2, 2, 2, 2};
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(d(k, 1), d_expected[k]) << "k = " << k;
    EXPECT_EQ(g(k, 1), g_expected[k]) << "k = " << k;
  }
}

TEST(SampleTime, SlowIntegratorUsesItsPeriodAndHolds) {
  // T = 0.03: y at hits k = 0, 3, 6, 9 is 0, 0.03, 0.06, 0.09 (forward Euler of u = 1).
  Simulator sim(compile_text(diagram(
      R"({"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "y", "type": "DiscreteIntegrator", "sample_time": 0.03},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "one", "to": "y"}, {"from": "y", "to": "log"})", kSim)));
  EXPECT_DOUBLE_EQ(sim.program().find("y")->block->period(), 0.03);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  const double expected[11] = {0, 0, 0, 0.03, 0.03, 0.03, 0.06, 0.06, 0.06, 0.09, 0.09};
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(m(k, 1), expected[k], 1e-15) << "k = " << k;
}

TEST(SampleTime, SubsystemSampleTimeIsInheritedByBlocksWithNone) {
  Simulator sim(compile_text(diagram(
      R"({"name": "sub", "type": "Subsystem", "sample_time": 0.02, "params": {"diagram": {
            "blocks": [
              {"name": "clk", "type": "Clock"},
              {"name": "g", "type": "Gain", "sample_time": 0.05},
              {"name": "y", "type": "Outport"}, {"name": "z", "type": "Outport"}],
            "links": [{"from": "clk", "to": ["y", "g"]}, {"from": "g", "to": "z"}]}}},
         {"name": "ylog", "type": "ToWorkspace"}, {"name": "zlog", "type": "ToWorkspace"})",
      R"({"from": "sub.y", "to": "ylog"}, {"from": "sub.z", "to": "zlog"})", kSim)));
  EXPECT_EQ(sim.program().find("sub/clk")->period_steps, 2);  // inherited
  EXPECT_EQ(sim.program().find("sub/g")->period_steps, 5);    // its own
  EXPECT_EQ(sim.program().find("ylog")->period_steps, 1);     // outside: base rate
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd y = sim.log("ylog"), z = sim.log("zlog");
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(y(k, 1), (k / 2 * 2) * 0.01) << "k = " << k;
    // g hits at k = 0, 5, 10 and reads the clock's held value there.
    EXPECT_EQ(z(k, 1), (k / 5 * 5 / 2 * 2) * 0.01) << "k = " << k;
  }
}

}  // namespace
}  // namespace blockrun::testing
