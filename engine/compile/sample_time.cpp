#include "engine/compile/sample_time.hpp"

#include <algorithm>
#include <cmath>

#include "engine/params.hpp"

namespace blockrun {

SampleTime sample_time_in_steps(const Json& written, const ParameterScope& scope, double dt, const Where& where) {
  Eigen::MatrixXd v;
  try {
    v = json_to_matrix(scope.evaluate(written, where), scope, false);
  } catch (const Error& e) {
    throw e.with_where(where);
  }
  if (v.cols() != 1 || v.rows() > 2)
    throw Error("sample_time must be a period or [period, offset], found " + written.dump(), where);
  const double period = v(0);
  const double offset = v.rows() == 2 ? v(1) : 0.0;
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
