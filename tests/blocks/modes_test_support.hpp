// Helpers for the tests of the blocks that watch zero-crossing functions
// (docs/diagram-format.md#events): a diagram written inline, run by the engine, its log `log` and
// its events; the located crossing times against closed forms.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::modes_test {

using blockrun::test::kPi;

struct ModesRun {
  Eigen::MatrixXd log;        // the ToWorkspace `log`: t, then its input's elements
  std::vector<Event> events;  // RunResult::events
};

// The simulation object: `solver` at rtol 1e-10, atol 1e-12, dt 0.1 from t_start to t_final,
// with zero crossing on (the default) or off.
inline std::string simulation(const std::string& solver, double t_start, double t_final, bool zero_crossing = true) {
  char text[256];
  std::snprintf(text, sizeof text,
                R"({"dt": 0.1, "t_start": %.17g, "t_final": %.17g, "solver": "%s", "rtol": 1e-10, "atol": 1e-12%s})",
                t_start, t_final, solver.c_str(), zero_crossing ? "" : R"(, "zero_crossing": false)");
  return text;
}

inline ModesRun run_modes(const std::string& blocks, const std::string& links, const std::string& simulation) {
  Simulator sim(testing::compile_text(testing::diagram(blocks, links, simulation)));
  const RunResult result = sim.run();
  EXPECT_TRUE(result.completed) << (result.failure ? result.failure->what() : "");
  return {sim.log("log"), result.events};
}

// The largest |t - expected| over the events of `block` with `detail` ("u - upper rising"),
// which must be as many as the expected times (else a failure, and infinity).
inline double time_error(const ModesRun& run, const std::string& block, const std::string& detail,
                         const std::vector<double>& expected) {
  std::vector<double> times;
  for (const Event& e : run.events)
    if (e.block == block && e.detail == detail) times.push_back(e.t);
  if (times.size() != expected.size()) {
    ADD_FAILURE() << block << " '" << detail << "': " << times.size() << " events, expected " << expected.size();
    return std::numeric_limits<double>::infinity();
  }
  double worst = 0;
  for (std::size_t i = 0; i < times.size(); ++i) worst = std::max(worst, std::abs(times[i] - expected[i]));
  return worst;
}

// The largest |x(t) - exact(t)| over the rows of the log, x in its first column after t.
template <class Exact>
double value_error(const ModesRun& run, Exact&& exact) {
  double worst = 0;
  for (Eigen::Index r = 0; r < run.log.rows(); ++r) worst = std::max(worst, std::abs(run.log(r, 1) - exact(run.log(r, 0))));
  return worst;
}

// The figures a test measured, for the report.
inline void print_measured(const std::string& what, double time_error, double value_error) {
  std::printf("[measured] %s: crossing times within %.2g s, grid values within %.2g\n", what.c_str(), time_error,
              value_error);
}

}  // namespace blockrun::modes_test
