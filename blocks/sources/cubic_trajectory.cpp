#include "blocks/sources/cubic_trajectory.hpp"

#include <charconv>

namespace blockrun::blocks {

BlockInfo CubicTrajectory::info() {
  return BlockInfo("CubicTrajectory", "sources",
                   "A point-to-point cubic with zero velocity at both ends. With D = t1 - t0, s = (t - t0)/D: "
                   "pos = initial + (final - initial)(3s^2 - 2s^3), vel = (final - initial)(6s - 6s^2)/D, "
                   "acc = (final - initial)(6 - 12s)/D^2 for t0 <= t <= t1; before t0 pos = initial and after "
                   "t1 pos = final, with vel = acc = 0.")
      .param(ParamSpec::vector("initial", nullptr, "the position at t0 (and before)"))
      .param(ParamSpec::vector("final", nullptr, "the position at t1 (and after); the same size as initial"))
      .param(ParamSpec::number("t0", nullptr, "the start time in seconds"))
      .param(ParamSpec::number("t1", nullptr, "the end time in seconds, > t0"))
      .output("pos", "the position, n x 1")
      .output("vel", "its time derivative, n x 1")
      .output("acc", "its second time derivative, n x 1");
}

CubicTrajectory::CubicTrajectory(const Params& params)
    : Block(params),
      initial_(params.vector("initial")),
      final_(params.vector("final")),
      t0_(params.number("t0")),
      t1_(params.number("t1")) {
  if (initial_.size() == 0) throw params.error("initial", "is empty", "give the start position as an array of numbers");
  if (final_.size() != initial_.size())
    throw params.error("final",
                       "has " + std::to_string(final_.size()) + (final_.size() == 1 ? " element" : " elements") +
                           " but 'initial' has " + std::to_string(initial_.size()),
                       "initial and final are positions of the same signal: give them the same size");
  if (!(t1_ > t0_))
    throw params.error("t1", "must be greater than t0 (t0 = " + number_text(t0_) + ", t1 = " + number_text(t1_) + ")",
                       "t1 is the end time of the motion, t0 its start");
  delta_ = final_ - initial_;
  add_output("pos");
  add_output("vel");
  add_output("acc");
  declare_output_repeatable();
}

void CubicTrajectory::infer_sizes(SizeContext& sizes) {
  const Size n{static_cast<int>(initial_.size()), 1};
  for (int i = 0; i < 3; ++i) sizes.set_output(i, n);
}

void CubicTrajectory::output(const Step& step) {
  // Element loops over the buffers (this runs every step): the same operations as the vector
  // expressions they replace, element by element.
  double* const pos = out(0).data();
  double* const vel = out(1).data();
  double* const acc = out(2).data();
  const long n = initial_.size();
  const double t = step.t;
  if (t < t0_ || t > t1_) {
    const double* const end = t < t0_ ? initial_.data() : final_.data();
    for (long i = 0; i < n; ++i) {
      pos[i] = end[i];
      vel[i] = 0;
      acc[i] = 0;
    }
    return;
  }
  const double D = t1_ - t0_;
  const double s = (t - t0_) / D;
  const double p = 3 * s * s - 2 * s * s * s, v = (6 * s - 6 * s * s) / D, a = (6 - 12 * s) / (D * D);
  const double* const initial = initial_.data();
  const double* const delta = delta_.data();
  for (long i = 0; i < n; ++i) {
    pos[i] = initial[i] + p * delta[i];
    vel[i] = v * delta[i];
    acc[i] = a * delta[i];
  }
}

}  // namespace blockrun::blocks
