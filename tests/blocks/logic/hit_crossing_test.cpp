// HitCrossing (docs/diagram-format.md#events): u = sin(5 t + 0.5) crosses 0 at t_k = (k pi - 0.5)/5,
// 0.528 (falling), 1.157 (rising) and 1.785 (falling). Located under ode45: the crossings in the event log, y = 1 at t*
// (a triggered subsystem fed by y logs the time) and at the grid time after it, 0 in the solver's
// steps (its integral is 0). Tested at the grid under ode4 and with zero_crossing false: y = 1 at
// 0.6, 1.2 and 1.8, the grid times after. And the refusals.
#include <cmath>
#include <numbers>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

using blockrun::test::vec;
using blockrun::test::kPi;

std::string crossing_diagram(const std::string& params, const std::string& simulation) {
  return diagram(R"({"name": "u", "type": "Sine", "params": {"frequency": 5, "phase": 0.5}},
    {"name": "hit", "type": "HitCrossing", "params": )" + params + R"(},
    {"name": "area", "type": "Integrator"},
    {"name": "when", "type": "Subsystem", "params": {"trigger": "rising", "diagram": {
      "blocks": [{"name": "clock", "type": "Clock"}, {"name": "log", "type": "ToWorkspace"}],
      "links": [{"from": "clock", "to": "log"}]}}},
    {"name": "y", "type": "ToWorkspace"}, {"name": "a", "type": "ToWorkspace"})",
                 R"({"from": "u", "to": "hit"}, {"from": "hit", "to": ["y", "area", "when.trigger"]}, {"from": "area", "to": "a"})",
                 simulation);
}
const char* const kOde45 = R"({"dt": 0.1, "t_final": 2, "solver": "ode45", "rtol": 1e-10, "atol": 1e-12})";

std::vector<double> times_of(const RunResult& result, const std::string& event) {
  std::vector<double> t;
  for (const Event& e : result.events)
    if (e.event == event && e.block == "hit") t.push_back(e.t);
  return t;
}

TEST(HitCrossing, LocatedUnderOde45) {
  Simulator sim(compile_text(crossing_diagram("{}", kOde45)));
  const RunResult result = sim.run();
  ASSERT_TRUE(result.completed);
  const std::vector<double> crossings = times_of(result, "crossing");
  ASSERT_EQ(crossings.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(crossings[i], ((i + 1) * kPi - 0.5) / 5, 1e-9);
  std::vector<std::string> details;
  for (const Event& e : result.events)
    if (e.block == "hit") details.push_back(e.detail);
  EXPECT_EQ(details, (std::vector<std::string>{"u - offset falling", "u - offset rising", "u - offset falling"}));
  // y = 1 at t*: the subsystem triggered by y's rising edge runs there.
  const Eigen::MatrixXd when = sim.log("when.log");
  ASSERT_EQ(when.rows(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(when(i, 1), ((i + 1) * kPi - 0.5) / 5, 1e-9);
  // ... and at the grid time after it; 0 elsewhere, and inside the solver's steps.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(21);
  y(6) = y(12) = y(18) = 1;
  EXPECT_EQ(sim.log("y").col(1), y);
  EXPECT_EQ(sim.log("a")(20, 1), 0.0);
}

TEST(HitCrossing, TestedAtTheGridWithoutLocating) {
  for (const char* simulation : {R"({"dt": 0.1, "t_final": 2, "solver": "ode4"})",
                                 R"({"dt": 0.1, "t_final": 2, "solver": "ode45", "zero_crossing": false})"}) {
    SCOPED_TRACE(simulation);
    Simulator sim(compile_text(crossing_diagram("{}", simulation)));
    const RunResult result = sim.run();
    ASSERT_TRUE(result.completed);
    // Reported by the block at the grid time whose interval holds the crossing.
    const std::vector<double> crossings = times_of(result, "crossing");
    ASSERT_EQ(crossings.size(), 3u);
    EXPECT_NEAR(crossings[0], 0.6, 1e-15);
    EXPECT_NEAR(crossings[1], 1.2, 1e-15);
    EXPECT_NEAR(crossings[2], 1.8, 1e-15);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(21);
    y(6) = y(12) = y(18) = 1;
    EXPECT_EQ(sim.log("y").col(1), y);
    EXPECT_EQ(sim.log("when.log").rows(), 3);
    // y is held over each step after a grid time where it is 1: three steps of 0.1 s.
    EXPECT_NEAR(sim.log("a")(20, 1), 0.3, 1e-12);
  }
}

TEST(HitCrossing, OffsetAndDirection) {
  // sin(5 t + 0.5) = 0.5 rising at 5 t + 0.5 = pi/6 and 2 pi + pi/6: t = 0.0047 and 1.2614.
  Simulator sim(compile_text(crossing_diagram(R"({"offset": 0.5, "direction": "rising"})", kOde45)));
  const RunResult result = sim.run();
  ASSERT_TRUE(result.completed);
  // The root finder leaves u - offset exactly at 0 at the second: leaving 0 upwards after it is
  // the same crossing, not a second one at the grid time 1.3 (CrossingWatch).
  const std::vector<double> crossings = times_of(result, "crossing");
  ASSERT_EQ(crossings.size(), 2u);
  EXPECT_NEAR(crossings[0], (kPi / 6 - 0.5) / 5, 1e-9);
  EXPECT_NEAR(crossings[1], (13 * kPi / 6 - 0.5) / 5, 1e-9);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(21);
  y(1) = y(13) = 1;
  EXPECT_EQ(sim.log("y").col(1), y);
  // The same under ode4: at the grid times after, 0.1 and 1.3.
  Simulator fixed(compile_text(crossing_diagram(R"({"offset": 0.5, "direction": "rising"})",
                                                R"({"dt": 0.1, "t_final": 2, "solver": "ode4"})")));
  ASSERT_TRUE(fixed.run().completed);
  EXPECT_EQ(fixed.log("y").col(1), y);
}

TEST(HitCrossing, RefusesAnUnknownDirectionWithTheNearName) {
  const std::string m = expect_error([] { compile_text(crossing_diagram(R"({"direction": "rsing"})", kOde45)); }).what();
  EXPECT_NE(m.find("'rsing' is not a choice"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'rising'?"), std::string::npos) << m;
  EXPECT_NE(m.find("hit"), std::string::npos) << m;
}

}  // namespace
}  // namespace blockrun::testing
