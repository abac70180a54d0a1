// The control examples of diagrams/control/ (the common blocks' (docs/diagram-format.md#48-simulinks-common-blocks) blocks in loops): each run's figures
// against closed forms and against an independent hand-written loop of the same equations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "robotics_diagram_support.hpp"

using namespace robotics_diagrams;

namespace {
// The times of the rows where column `c` goes from <= level to > level (rising crossings).
std::vector<double> rising_edges(const Eigen::MatrixXd& log, int c, double level, double t_from = 0) {
  std::vector<double> times;
  for (Eigen::Index r = 1; r < log.rows(); ++r)
    if (log(r, 0) >= t_from && log(r - 1, c) <= level && log(r, c) > level) times.push_back(log(r, 0));
  return times;
}
std::vector<double> falling_edges(const Eigen::MatrixXd& log, int c, double level, double t_from = 0) {
  std::vector<double> times;
  for (Eigen::Index r = 1; r < log.rows(); ++r)
    if (log(r, 0) >= t_from && log(r - 1, c) > level && log(r, c) <= level) times.push_back(log(r, 0));
  return times;
}
// The first time at or after t0 where column c reaches `level` (rising).
double first_reaching(const Eigen::MatrixXd& log, int c, double level, double t0) {
  for (Eigen::Index r = 0; r < log.rows(); ++r)
    if (log(r, 0) >= t0 - 1e-9 && log(r, c) >= level) return log(r, 0);
  return NAN;
}
}  // namespace

TEST(Thermostat, CyclesInsideItsBandWithTheClosedFormPeriod) {
  const DiagramRun run = run_diagram("control/thermostat.json");
  ASSERT_TRUE(run.result.completed);
  const Eigen::MatrixXd T = run.log("log_T"), heater = run.log("log_heater");
  ASSERT_EQ(T.rows(), 14401);

  // The same loop by hand: the Relay's state, then forward Euler of T' = (0 - T)/1800 + u/60.
  double temp = 15;
  bool on = false;
  double worst = 0;
  for (Eigen::Index k = 0; k < T.rows(); ++k) {
    const double e = 20 - temp;
    on = e >= 0.5 ? true : e <= -0.5 ? false : on;
    const double u = on ? 1 : 0;
    worst = std::max({worst, std::abs(T(k, 1) - temp), std::abs(heater(k, 1) - u)});
    temp += 1.0 * ((0 - temp) * (1.0 / 1800) + (1.0 / 60) * u);
  }
  EXPECT_LT(worst, 1e-12);

  // After the warm-up: the heater's on and off times against tau ln(...) of the continuous plant.
  const std::vector<double> ons = rising_edges(heater, 1, 0.5, 3000), offs = falling_edges(heater, 1, 0.5, 3000);
  ASSERT_GE(ons.size(), 10u);
  ASSERT_GE(offs.size(), 10u);
  const double period = (ons.back() - ons.front()) / static_cast<double>(ons.size() - 1);
  const double off_first = *std::upper_bound(offs.begin(), offs.end(), ons.front());
  const double on_time = off_first - ons.front();
  const double on_exact = 1800 * std::log((30 - 19.5) / (30 - 20.5)), off_exact = 1800 * std::log(20.5 / 19.5);
  double lo = 1e9, hi = -1e9, duty = 0;
  long rows = 0;
  for (Eigen::Index k = 0; k < T.rows(); ++k)
    if (T(k, 0) >= 3000) lo = std::min(lo, T(k, 1)), hi = std::max(hi, T(k, 1)), duty += heater(k, 1), ++rows;
  duty /= static_cast<double>(rows);
  std::printf("[claim] thermostat: period %.1f s (continuous plant: %.1f), on %.0f s (%.1f), duty %.3f (%.3f); "
              "T in [%.4f, %.4f] after 3000 s; first switch off at t = %.0f s\n",
              period, on_exact + off_exact, on_time, on_exact, duty, on_exact / (on_exact + off_exact), lo, hi,
              falling_edges(heater, 1, 0.5).front());
  // Each switch comes at the first step past its threshold and acts one step later (forward
  // Euler): a few seconds per cycle at dt = 1 s.
  EXPECT_NEAR(period, on_exact + off_exact, 4);
  EXPECT_NEAR(on_time, on_exact, 3);
  EXPECT_NEAR(duty, on_exact / (on_exact + off_exact), 0.01);
  EXPECT_GT(lo, 19.5 - 0.03);
  EXPECT_LT(hi, 20.5 + 0.03);
  EXPECT_LT(lo, 19.5);  // the relay switches only once the band's edge is reached
  EXPECT_GT(hi, 20.5);
}

TEST(PidAntiwindup, ClampingRemovesTheOvershootOfTheWindup) {
  const DiagramRun run = run_diagram("control/pid_antiwindup.json");
  ASSERT_TRUE(run.result.completed);
  const Eigen::MatrixXd c = run.log("log_clamped"), w = run.log("log_windup");

  // Both loops by hand: PI with P = 2, I = 3, limits 1.2, plant y' = u - y, dt = 0.01.
  for (const bool clamp : {true, false}) {
    const Eigen::MatrixXd& log = clamp ? c : w;
    double x = 0, y = 0, worst = 0;
    for (Eigen::Index k = 0; k < log.rows(); ++k) {
      const double t = 0.01 * static_cast<double>(k);
      const double e = (t < 0.5 ? 0.0 : 1.0) - y;
      const double raw = 2 * e + 3 * x;
      const double u = std::min(std::max(raw, -1.2), 1.2);
      worst = std::max({worst, std::abs(log(k, 1) - y), std::abs(log(k, 2) - u)});
      const bool hold = clamp && ((raw > 1.2 && 3 * e > 0) || (raw < -1.2 && 3 * e < 0));
      if (!hold) x += 0.01 * e;
      y += 0.01 * ((u - y) * 1.0);
    }
    EXPECT_LT(worst, 1e-12) << (clamp ? "clamped" : "windup");
  }

  const double over_c = c.col(1).maxCoeff() - 1, over_w = w.col(1).maxCoeff() - 1;
  auto settle = [](const Eigen::MatrixXd& log) {  // the last time outside 2% of the setpoint
    for (Eigen::Index k = log.rows() - 1; k >= 0; --k)
      if (std::abs(log(k, 1) - 1) > 0.02) return log(k, 0);
    return 0.0;
  };
  std::printf("[claim] anti-windup: overshoot %.2f%% with clamping, %.2f%% without; 2%% settling at t = %.2f s "
              "and %.2f s (step at 0.5 s)\n",
              100 * over_c, 100 * over_w, settle(c), settle(w));
  EXPECT_LT(over_c, 0.01);
  EXPECT_GT(over_w, 0.10);
  EXPECT_LT(settle(c), settle(w));
  // The actuator saturates in both loops at the start of the step.
  EXPECT_EQ(c(51, 2), 1.2);
  EXPECT_EQ(w(51, 2), 1.2);
}

TEST(GainScheduling, TheScheduleKeepsTheStepResponsesAlike) {
  const DiagramRun scheduled = run_diagram("control/gain_scheduling.json");
  const DiagramRun fixed = run_diagram("control/gain_scheduling.json", {{"schedule", 0}});
  ASSERT_TRUE(scheduled.result.completed && fixed.result.completed);
  // log columns: t, r, y, u, K
  auto rise_times = [](const Eigen::MatrixXd& log) {
    std::vector<double> rise;
    const double steps[][3] = {{0, 0, 0.25}, {15, 0.25, 1.0}, {30, 1.0, 1.75}};
    for (const auto& s : steps) {
      const double a = first_reaching(log, 2, s[1] + 0.1 * (s[2] - s[1]), s[0]);
      const double b = first_reaching(log, 2, s[1] + 0.9 * (s[2] - s[1]), s[0]);
      rise.push_back(b - a);
    }
    return rise;
  };
  const std::vector<double> rs = rise_times(scheduled.log("log")), rf = rise_times(fixed.log("log"));
  const double spread_s = *std::max_element(rs.begin(), rs.end()) / *std::min_element(rs.begin(), rs.end());
  const double spread_f = *std::max_element(rf.begin(), rf.end()) / *std::min_element(rf.begin(), rf.end());
  std::printf("[claim] gain scheduling: 10-90%% rise times %.2f, %.2f, %.2f s scheduled (spread %.2fx); "
              "%.2f, %.2f, %.2f s with the fixed gain (spread %.2fx)\n",
              rs[0], rs[1], rs[2], spread_s, rf[0], rf[1], rf[2], spread_f);
  EXPECT_LT(spread_s, 1.3);
  EXPECT_GT(spread_f, 3.0);
  // The scheduled gain is 1/(0.5 + y) on the table's breakpoints and the setpoint is reached.
  const Eigen::MatrixXd log = scheduled.log("log");
  const Eigen::Index end = log.rows() - 1;
  EXPECT_NEAR(log(end, 2), 1.75, 1e-3);
  EXPECT_NEAR(log(end, 4), 0.5 + (1.75 - 1.5) / 0.5 * (0.4 - 0.5), 1e-3);  // K(1.75), interpolated
  // And an independent loop of the same equations.
  double x = 0, y = 0, worst = 0;
  const double bp[] = {0, 0.5, 1, 1.5, 2}, tb[] = {2, 1, 2.0 / 3, 0.5, 0.4};
  for (Eigen::Index k = 0; k < log.rows(); ++k) {
    const double t = 0.01 * static_cast<double>(k);
    const double r = t < 15 ? 0.25 : t < 30 ? 1.0 : 1.75;
    const double e = r - y;
    const double v = 3 * e + 2 * x;
    int i = 0;
    while (i < 3 && y >= bp[i + 1]) ++i;
    const double K = y <= 0 ? 2 : y >= 2 ? 0.4 : tb[i] + (y - bp[i]) / (bp[i + 1] - bp[i]) * (tb[i + 1] - tb[i]);
    const double u = v * K;
    worst = std::max({worst, std::abs(log(k, 2) - y), std::abs(log(k, 3) - u)});
    x += 0.01 * e;
    y += 0.01 * ((-y + (0.5 + y) * u) / 1);
  }
  EXPECT_LT(worst, 1e-9);
}

// control/enabled_sample_and_hold.json: enabled for t mod 1 < 0.5 (the steps 100 n .. 100 n + 49),
// `track` follows u = sin(pi t) and then holds sin(pi (n + 0.49)); `window` (reset) integrates u
// from zero over [n, n + 0.5] and holds its value at the last enabled step,
// (cos(pi n) - cos(pi (n + 0.49)))/pi, RK4 at h = 0.01 (error ~1e-11).
TEST(EnabledSampleAndHold, HoldsTheLastEnabledValueAndResetsTheWindowIntegral) {
  const DiagramRun run = run_diagram("control/enabled_sample_and_hold.json");
  ASSERT_TRUE(run.result.completed);
  const Eigen::MatrixXd m = run.log("log");
  ASSERT_EQ(m.rows(), 401);
  const double pi = std::acos(-1.0);
  for (Eigen::Index k = 0; k < m.rows(); ++k) {
    const double t = m(k, 0);
    const long n = k / 100;
    const bool enabled = k % 100 < 50;
    EXPECT_EQ(m(k, 2), enabled ? 1.0 : 0.0) << "t = " << t;
    const double last = enabled ? t : static_cast<double>(n) + 0.49;  // the last enabled step
    EXPECT_NEAR(m(k, 3), std::sin(pi * last), 1e-12) << "t = " << t;
    EXPECT_NEAR(m(k, 4), (std::cos(pi * static_cast<double>(n)) - std::cos(pi * last)) / pi, 1e-9) << "t = " << t;
  }
}
