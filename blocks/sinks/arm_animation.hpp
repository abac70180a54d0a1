#pragma once

#include <optional>
#include <string>
#include <vector>

#include "blocks/robotics/robot/kinematics.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"
#include "blocks/pictures/animation.hpp"

namespace blockrun::blocks {

// ArmAnimation (q ->), docs/diagram-format.md#44-sinks: the arm of `robot` moving through the logged joint values, drawn
// in 3-D when the run ends (also after a failed run, for what was recorded): DIR/<name>.gif
// (blocks/pictures/animation draws it), or .mp4 through ffmpeg, or .html (the 3-D viewer of
// blocks/pictures/report). The block records the joint values and turns them into points in space
// (arm_motion); the picture makers draw those.
//   Drawn: the base column from the floor up to the base frame, the links as segments through the
//   DH frame origins (base, frame 1..n, tool; a link with both d and a goes through its elbow
//   p_{i-1} + d_i z_{i-1}), the joints marked (circles revolute, squares prismatic), the floor
//   (a grid on z = 0), the end effector's path so far (`trace`) and, when `desired` names a CSV
//   file, the desired path (columns `desired_columns`) from the start. The axis ranges are fixed
//   from the whole run with equal scales, so the view does not jump.
//   Frames: one every 1/fps seconds of simulated time from t_start (the joint values of the first
//   hit at or after each frame time), floor(T*fps) + 1 frames for a run of T seconds, at most
//   `max_frames` (longer runs are spread evenly over max_frames frames, so the clip plays faster
//   than real time). q is kept only at frame times, in a buffer sized before the run: memory and
//   file size follow the frame count, not the step count. GIF frame delays are whole hundredths
//   of a second, so 30 fps plays at 100/3 fps.
class ArmAnimation : public Block, public pictures::ArmMotionSource {
 public:
  static BlockInfo info();
  explicit ArmAnimation(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void start(RunSetup& setup) override;
  void record(const Step& step) override;
  void finish(const RunEnd& end) override;

  // The formats this build writes.
  static std::vector<std::string> formats();
  // Frames of a run of `duration` seconds at `fps`, capped at `max_frames`.
  static long frame_count(double duration, double fps, long max_frames);
  // The recorded frames in space: per frame t, q, the links' polyline through the DH frame
  // origins, the joints' positions, the end effector; the base column and the desired path. No
  // poses before a run with an out dir has recorded.
  pictures::ArmMotion arm_motion() const override;

 private:
  pictures::ArmPose pose(robot::Kinematics& kin, double t, const Eigen::VectorXd& q) const;

  robot::Robot robot_;
  double fps_;
  bool trace_;
  std::string format_;
  long max_frames_;
  int width_ = 640, height_ = 540;
  double view_rot_x_ = 60, view_rot_z_ = 30;
  std::vector<Eigen::Vector3d> desired_;
  std::string name_;

  // Per run
  std::string log_name_;
  std::optional<std::filesystem::path> out_dir_;
  std::filesystem::path ffmpeg_;
  long frames_ = 0;      // frames planned
  long recorded_ = 0;    // frames recorded so far
  double t_start_ = 0, frame_period_ = 0, tolerance_ = 0;
  std::vector<double> q_;  // frames_ x n, preallocated in start
  std::vector<double> t_;  // frames_
};

}  // namespace blockrun::blocks
