#include "engine/compile/sample_time.hpp"

#include <algorithm>
#include <cmath>

#include "engine/params.hpp"

namespace blockrun {

namespace {

// Simulink's special sample times: -1 (inherited), 0 (continuous) and inf (constant) are what a
// block without `sample_time` is here (docs/diagram-format.md#sample-times-and-hits and
// #which-blocks-are-continuous-rate), so the refusal says to leave it out.
void refuse_simulink_special(double period, const Where& where) {
  const char* const without =
      "leave \"sample_time\" out: a block without one takes its Subsystem's sample_time, else runs at the base "
      "rate dt, or is continuous-rate under a continuous solver; see docs/diagram-format.md, sections 3 and 3.1";
  if (period == -1)
    throw Error("sample_time -1 is Simulink's \"inherited\"; here a block inherits its rate when it has no "
                "sample_time",
                where, without);
  if (period == 0)
    throw Error("sample_time 0 is Simulink's \"continuous\"; here a block is continuous-rate when it has no "
                "sample_time and the solver is a continuous one, such as ode45",
                where, without);
  if (std::isinf(period) && period > 0)
    throw Error("sample_time inf is Simulink's \"constant\"; here a block whose output never changes needs no "
                "sample_time",
                where, without);
}

}  // namespace

SampleTime sample_time_in_steps(const Json& written, const ParameterScope& scope, double dt, const Where& where) {
  Eigen::MatrixXd v;
  try {
    v = json_to_matrix(scope.evaluate(written, where), scope, /*allow_inf=*/true);  // inf: refused below
  } catch (const Error& e) {
    throw e.with_where(where);
  }
  if (v.cols() != 1 || v.rows() > 2)
    throw Error("sample_time must be a period or [period, offset], found " + written.dump(), where);
  const double period = v(0);
  const double offset = v.rows() == 2 ? v(1) : 0.0;
  refuse_simulink_special(period, where);
  auto steps_of = [&](double seconds, const char* what) {
    const double ratio = seconds / dt;
    if (!(std::abs(ratio) < 1e15))
      throw Error(std::string("sample_time ") + what + " " + number_text(seconds) + " is too large for dt = " +
                      number_text(dt) + " (more than 1e15 steps)",
                  where);
    const long steps = std::lround(ratio);
    if (std::abs(ratio - static_cast<double>(steps)) > 1e-9 * std::max(1.0, std::abs(ratio)))
      throw Error(std::string("sample_time ") + what + " " + number_text(seconds) + " is not a whole multiple of dt = " +
                      number_text(dt),
                  where, "try " + number_text(static_cast<double>(std::max(1L, steps)) * dt));
    return steps;
  };
  SampleTime s;
  s.period = steps_of(period, "period");
  s.offset = steps_of(offset, "offset");
  if (s.period < 1) throw Error("sample_time period must be > 0, found " + written.dump(), where);
  if (s.offset < 0 || s.offset >= s.period)
    throw Error("sample_time offset must satisfy 0 <= offset < period, found " + written.dump(), where);
  return s;
}

}  // namespace blockrun
