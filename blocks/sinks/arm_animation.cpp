#include "blocks/sinks/arm_animation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "blocks/robotics/robot/robot.hpp"
#include "blocks/robotics/robot_cache.hpp"
#include "engine/error.hpp"
#include "engine/io/csv.hpp"
#include "engine/io/file_cache.hpp"
#include "blocks/pictures/animation.hpp"
#include "blocks/pictures/external_programs.hpp"
#include "blocks/pictures/raster.hpp"
#include "blocks/pictures/report.hpp"

namespace fs = std::filesystem;

namespace blockrun::blocks {

namespace {

// The desired path: the named columns (x, y, z) of a CSV file with a header row.
std::vector<Eigen::Vector3d> read_desired(const Params& params, const std::string& file,
                                 const std::vector<std::string>& columns) {
  if (columns.size() != 3)
    throw params.error("desired_columns", "names " + std::to_string(columns.size()) + " columns, expected 3 (x, y, z)");
  std::optional<CsvReader> opened = CsvReader::open(file, Where::in_file(file));
  if (!opened) throw params.error("desired", "cannot read '" + file + "'");
  CsvReader& reader = *opened;
  CsvRecord record;
  const std::vector<std::string> header = reader.next(record) ? record.texts() : std::vector<std::string>{};
  std::vector<std::size_t> index;
  for (const auto& c : columns) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end())
      throw params.error("desired_columns", "'" + file + "' has no column '" + c + "'", did_you_mean(c, header));
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<Eigen::Vector3d> out;
  while (reader.next(record)) {
    Eigen::Vector3d p;
    for (std::size_t k = 0; k < 3; ++k) {
      double v = 0;
      if (index[k] >= record.fields.size() || parse_csv_number(record.fields[index[k]].text, v) != CsvNumber::Ok)
        throw Error("column '" + columns[k] + "' is not a finite number",
                    reader.where(record.line, static_cast<int>(index[k]) + 1));
      p[static_cast<Eigen::Index>(k)] = v;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<std::string> ArmAnimation::formats() { return {"gif", "mp4", "html"}; }

long ArmAnimation::frame_count(double duration, double fps, long max_frames) {
  const long full = static_cast<long>(std::floor(std::max(duration, 0.0) * fps + 1e-9)) + 1;
  return std::max(1L, std::min(full, max_frames));
}

BlockInfo ArmAnimation::info() {
  BlockInfo info("ArmAnimation", "sinks",
                 "The arm of `robot` moving through the joint values q, drawn in 3-D by blockrun itself (text in "
                 "DejaVu Sans, package fonts-dejavu-core) when the run ends, also after a failed run: "
                 "DIR/<name>.<format>. Formats offered by "
                 "this build: gif (default), mp4 (needs ffmpeg, package ffmpeg) and html (a self-contained page, the arm "
                 "in 3-D with three.js: play, pause, time slider, speed, orbit, zoom). Drawn: the "
                 "base column, the links through the DH frame origins (base, frame 1..n, tool), the joints "
                 "(circles revolute, squares prismatic), the floor z = 0 as a grid, the end effector's path so far "
                 "(`trace`) and the desired path (`desired`); fixed axes with equal scales over the whole run. One "
                 "frame every 1/fps s of simulated time from t_start, floor(T*fps) + 1 frames for a run of T s, at "
                 "most `max_frames` (longer runs are spread over max_frames frames). q is kept only at frame "
                 "times: memory and file size follow the frames, not the steps. Without an out dir it draws "
                 "nothing.");
  info.param(robot_param("robot", "the robot whose arm is drawn"))
      .param(ParamSpec::number("fps", 30, "frames per second of simulated time (and of playback)"))
      .param(ParamSpec::boolean("trace", true, "draw the end effector's path as it goes"))
      .param(ParamSpec::string("format", "gif", "gif | mp4 | html (this build offers all three)"))
      .param(ParamSpec::integer("max_frames", 1800, "at most this many frames (a long run is spread over them)"))
      .param(ParamSpec::string("desired", nullptr,
                               "a CSV file (header row of names) with the desired path, drawn dashed beside the arm")
                 .may_be_absent())
      .param(ParamSpec::strings("desired_columns", Json::array({"x", "y", "z"}),
                                "the desired file's columns for x, y, z"))
      .param(ParamSpec::vector("size", Json::array({640, 540}), "the picture's width and height in pixels"))
      .param(ParamSpec::vector("view", Json::array({60, 30}),
                               "the view (as gnuplot's `set view`): rotation about the screen x axis, then about the z axis, degrees"))
      .input("q", "the joint values, n x 1 for a robot of n joints");
  return info;
}

ArmAnimation::ArmAnimation(const Params& params)
    : Block(params),
      fps_(params.number("fps")),
      trace_(params.boolean("trace")),
      format_(params.string("format")),
      max_frames_(params.integer("max_frames")) {
  name_ = params.block().substr(params.block().rfind('/') + 1);
  const Definition& ref = params.definition("robot");
  try {
    robot_ = *cached_robot(ref);  // parsed once per robot definition (a sweep compiles once per case)
  } catch (const Error& e) {
    throw params.error("robot", e.message(), e.hint());
  }
  if (!(fps_ > 0) || fps_ > 1000) throw params.error("fps", "must be > 0 and <= 1000");
  const auto offered = formats();
  if (std::find(offered.begin(), offered.end(), format_) == offered.end())
    throw params.error("format", "'" + format_ + "' is not offered by this build",
                       "offered: " + join(offered) + (format_ == "html" ? "" : "; " + did_you_mean(format_, offered)));
  if (max_frames_ < 1) throw params.error("max_frames", "must be >= 1");
  const Eigen::VectorXd size = params.vector("size");
  if (size.size() != 2 || size[0] < 100 || size[1] < 100 || size[0] > 4000 || size[1] > 4000)
    throw params.error("size", "expected [width, height], each 100 .. 4000 pixels");
  width_ = static_cast<int>(size[0]);
  height_ = static_cast<int>(size[1]);
  const Eigen::VectorXd view = params.vector("view");
  if (view.size() != 2) throw params.error("view", "expected [rot_x, rot_z] in degrees");
  view_rot_x_ = std::clamp(view[0], 0.0, 180.0);
  view_rot_z_ = std::fmod(std::fmod(view[1], 360.0) + 360.0, 360.0);
  if (params.has("desired"))
    desired_ = *read_cached<std::vector<Eigen::Vector3d>>(  // once per sweep, not once per case
        params.resolve_path(params.string("desired")), join(params.strings("desired_columns"), "\n"),
        [&] { return read_desired(params, params.resolve_path(params.string("desired")), params.strings("desired_columns")); });
  add_input("q", true);
  declare_sink();
}

void ArmAnimation::infer_sizes(SizeContext& sizes) {
  expect_joint_vector(sizes, 0, robot_);
}

void ArmAnimation::start(RunSetup& setup) {
  log_name_ = setup.log_name;
  out_dir_ = setup.pictures ? setup.out_dir : std::nullopt;
  recorded_ = 0;
  frames_ = 0;
  if (!out_dir_) return;
  if (format_ != "html") pictures::require_sans_font("the ArmAnimation '" + setup.log_name + "'");
  if (format_ == "mp4") ffmpeg_ = pictures::require_program("ffmpeg", "ffmpeg", "the ArmAnimation '" + setup.log_name + "' as mp4");
  const double duration = static_cast<double>(setup.steps) * setup.dt;
  frames_ = frame_count(duration, fps_, max_frames_);
  t_start_ = setup.t_start;
  // Capped: the frames spread evenly over the run instead of one every 1/fps.
  const bool capped = frames_ < frame_count(duration, fps_, std::numeric_limits<long>::max());
  frame_period_ = capped && frames_ > 1 ? duration / static_cast<double>(frames_ - 1) : 1.0 / fps_;
  tolerance_ = setup.dt * 1e-6;
  q_.assign(static_cast<std::size_t>(frames_) * robot_.dof(), 0.0);
  t_.assign(static_cast<std::size_t>(frames_), 0.0);
}

void ArmAnimation::record(const Step& step) {
  if (recorded_ >= frames_) return;
  const auto q = in(0);
  const int n = robot_.dof();
  while (recorded_ < frames_ && step.t >= t_start_ + static_cast<double>(recorded_) * frame_period_ - tolerance_) {
    std::copy(q.data(), q.data() + n, q_.data() + recorded_ * n);
    t_[recorded_] = step.t;
    ++recorded_;
  }
}

void ArmAnimation::finish(const RunEnd& end) {
  if (!out_dir_ || recorded_ == 0) return;
  const fs::path file = *out_dir_ / (log_name_ + "." + format_);
  if (end.files_written) end.files_written->push_back(file);
  fs::create_directories(*out_dir_);
  pictures::AnimationStyle style;
  style.width = width_;
  style.height = height_;
  style.view_rot_x = view_rot_x_;
  style.view_rot_z = view_rot_z_;
  // Drawn after the run, beside the other pictures.
  end.later([motion = arm_motion(), style, file, format = format_, ffmpeg = ffmpeg_] {
    if (format == "html") report::write_arm_viewer(motion, file);
    else if (format == "mp4") pictures::write_mp4(motion, style, ffmpeg, file);
    else pictures::write_gif(motion, style, file);
  });
}

// The arm: base frame, then each joint's elbow (where the DH transform turns a corner) and frame
// origin, then the tool.
pictures::ArmPose ArmAnimation::pose(robot::Kinematics& kin, double t, const Eigen::VectorXd& q) const {
  const int n = robot_.dof();
  const bool modified = robot_.convention != robot::Convention::Standard;  // axis joints too: on frame i
  kin.update(q);
  pictures::ArmPose pose;
  pose.t = t;
  pose.q.assign(q.data(), q.data() + n);
  pose.links.push_back(kin.frame(0).translation());
  for (int i = 1; i <= n; ++i) {
    const auto& prev = kin.frame(i - 1);
    const robot::Joint& joint = robot_.joints[i - 1];
    const bool elbow = std::abs(robot::joint_d(joint, q[i - 1])) > 1e-12 && std::abs(joint.a) > 1e-12;
    if (!modified) {
      pose.joints.push_back(prev.translation());
      if (elbow) pose.links.push_back(prev.translation() + robot::joint_d(joint, q[i - 1]) * prev.linear().col(2));
    } else {
      if (elbow) pose.links.push_back(prev.translation() + joint.a * prev.linear().col(0));
      pose.joints.push_back(kin.frame(i).translation());
    }
    pose.links.push_back(kin.frame(i).translation());
  }
  pose.end_effector = kin.frame(n + 1).translation();
  pose.links.push_back(pose.end_effector);
  return pose;
}

pictures::ArmMotion ArmAnimation::arm_motion() const {
  pictures::ArmMotion motion;
  motion.name = log_name_;
  motion.block = name_;
  motion.robot = robot_.name;
  motion.fps = fps_;
  motion.trace = trace_;
  for (const auto& joint : robot_.joints) motion.prismatic.push_back(joint.type == robot::JointType::Prismatic);
  const Eigen::Vector3d b = robot_.base.translation();
  motion.base = b;
  motion.base_foot = Eigen::Vector3d(b.x(), b.y(), 0.0);
  motion.desired = desired_;
  const int n = robot_.dof();
  robot::Kinematics kin(robot_);
  for (long j = 0; j < recorded_; ++j)
    motion.poses.push_back(pose(kin, t_[j], Eigen::Map<const Eigen::VectorXd>(q_.data() + j * n, n)));
  return motion;
}

}  // namespace blockrun::blocks
