// ZeroOrderHold: y = u at each hit, held between, zeros before the first hit; a discrete block.
#include <gtest/gtest.h>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/engine/engine_helpers.hpp"

using namespace blockrun;
using namespace blockrun::testing;

TEST(ZeroOrderHold, PassesItsInputAtAHit) {
  BlockHarness h(standard_registry(), "ZeroOrderHold", Json::object(), {{2, 2}});
  EXPECT_TRUE(h.block().input_port(0).feedthrough);
  EXPECT_TRUE(h.block().has_state());  // discrete: it keeps its own period
  EXPECT_EQ(h.output_size(), (Size{2, 2}));
  Eigen::MatrixXd u(2, 2);
  u << 1, 2, 3, 4;
  h.set_input(0, u);
  EXPECT_EQ(h.step(), u);
}

TEST(ZeroOrderHold, HoldsBetweenHitsAndIsZeroBeforeTheFirst) {
  // A Clock sampled every 0.3 s from 0.1 s on, dt 0.1: hits at k = 1, 4, 7.
  Simulator sim(compile_text(diagram(
      R"({"name": "c", "type": "Clock"}, {"name": "zoh", "type": "ZeroOrderHold", "sample_time": [0.3, 0.1]},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "c", "to": "zoh"}, {"from": "zoh", "to": "log"})", R"({"dt": 0.1, "t_final": 0.8})")));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 9);
  const double expected[] = {0, 0.1, 0.1, 0.1, 0.4, 0.4, 0.4, 0.7, 0.7};
  for (int k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(m(k, 1), expected[k]) << k;
}
