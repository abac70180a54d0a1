// The arm's animation (ArmAnimation, docs/diagram-format.md#44-sinks): the recorded motion of a robot arm, as points in
// space, drawn frame by frame into a GIF (or an mp4 through ffmpeg). blockrun draws these frames
// itself (pictures/raster through cairo, pictures/gif through giflib): an orthographic view like gnuplot's `set view rot_x,
// rot_z` with equal scales, the floor grid, the box, tics and a legend. No gnuplot: 151 frames
// take a fraction of a second instead of seconds.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace blockrun::pictures {

// One recorded moment of the arm.
struct ArmPose {
  double t = 0;
  std::vector<double> q;                 // the joint values
  std::vector<Eigen::Vector3d> links;    // the links' polyline: base frame, elbows, frames, tool
  std::vector<Eigen::Vector3d> joints;   // each joint's position, in joint order
  Eigen::Vector3d end_effector = Eigen::Vector3d::Zero();
};

// What an ArmAnimation recorded, in space: everything its pictures show.
struct ArmMotion {
  std::string name;                      // the log name (the file's stem)
  std::string block;                     // the block's own name, for the title
  std::string robot;
  double fps = 30;
  bool trace = true;                     // draw the end effector's path so far
  std::vector<bool> prismatic;           // per joint: a square marker instead of a circle
  std::vector<ArmPose> poses;
  Eigen::Vector3d base_foot = Eigen::Vector3d::Zero(), base = Eigen::Vector3d::Zero();  // the base column
  std::vector<Eigen::Vector3d> desired;  // the desired path, maybe empty
};

// Blocks that record an arm's motion; the report finds them through this.
class ArmMotionSource {
 public:
  virtual ~ArmMotionSource() = default;
  // Empty poses before a run with an out dir has recorded.
  virtual ArmMotion arm_motion() const = 0;
};

struct AnimationStyle {
  int width = 640, height = 540;
  double view_rot_x = 60, view_rot_z = 30;  // degrees, as gnuplot's `set view`
};

// Writes `file`, an animated GIF that loops, one frame per pose shown 1/fps s (rounded to
// hundredths of a second, GIF's unit). Needs the DejaVu Sans font (fonts-dejavu-core).
void write_gif(const ArmMotion& motion, const AnimationStyle& style, const std::filesystem::path& file);

// Writes `file`, an H.264 mp4 at fps, the frames piped raw into `ffmpeg` (a path from
// require_program).
void write_mp4(const ArmMotion& motion, const AnimationStyle& style, const std::filesystem::path& ffmpeg,
               const std::filesystem::path& file);

}  // namespace blockrun::pictures
