#include "blocks/sinks/arm_animation.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "blocks/robotics/model/robot.hpp"
#include "engine/error.hpp"
#include "blocks/report/report.hpp"
#include "blocks/visual.hpp"

namespace fs = std::filesystem;

namespace blockrun::blocks {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// The desired path: the named columns (x, y, z) of a CSV file with a header row.
std::vector<double> read_desired(const Params& params, const std::string& file,
                                 const std::vector<std::string>& columns) {
  if (columns.size() != 3)
    throw params.error("desired_columns", "names " + std::to_string(columns.size()) + " columns, expected 3 (x, y, z)");
  std::ifstream in(file);
  if (!in) throw params.error("desired", "cannot read '" + file + "'");
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::size_t> index;
  for (const auto& c : columns) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end())
      throw params.error("desired_columns", "'" + file + "' has no column '" + c + "'", did_you_mean(c, header));
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<double> out;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    const auto cells = split(line);
    for (std::size_t k = 0; k < 3; ++k) {
      double v = 0;
      std::size_t used = 0;
      bool ok = index[k] < cells.size();
      if (ok) {
        try {
          v = std::stod(cells[index[k]], &used);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok || used != cells[index[k]].size() || !std::isfinite(v)) {
        Where w;
        w.file = file;
        w.line = number;
        w.column = static_cast<int>(index[k]) + 1;
        throw Error("column '" + columns[k] + "' is not a finite number", w);
      }
      out.push_back(v);
    }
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
                 "The arm of `robot` moving through the joint values q, drawn in 3-D by gnuplot (package "
                 "gnuplot-nox) when the run ends, also after a failed run: DIR/<name>.<format>. Formats offered by "
                 "this build: gif (default), mp4 (needs ffmpeg, package ffmpeg) and html (a self-contained page, the arm "
                 "in 3-D with three.js: play, pause, time slider, speed, orbit, zoom; needs no gnuplot). Drawn: the "
                 "base column, the links through the DH frame origins (base, frame 1..n, tool), the joints "
                 "(circles revolute, squares prismatic), the floor z = 0 as a grid, the end effector's path so far "
                 "(`trace`) and the desired path (`desired`); fixed axes with equal scales over the whole run. One "
                 "frame every 1/fps s of simulated time from t_start, floor(T*fps) + 1 frames for a run of T s, at "
                 "most `max_frames` (longer runs are spread over max_frames frames). q is kept only at frame "
                 "times: memory and file size follow the frames, not the steps. Without an out dir it draws "
                 "nothing.");
  info.param(ParamSpec::robot("robot", "the robot whose arm is drawn"))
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
                               "gnuplot's view: rotation about the screen x axis, then about the z axis, degrees"))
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
  const RobotRef& ref = params.robot("robot");
  try {
    robot_ = robot::robot_from_json(ref.definition, ref.name, ref.source);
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
    desired_ = read_desired(params, params.resolve_path(params.string("desired")), params.strings("desired_columns"));
  add_input("q", true);
  declare_sink();
}

void ArmAnimation::infer_sizes(SizeContext& sizes) {
  sizes.expect_input(0, {robot_.dof(), 1}, "robot '" + robot_.name + "' has " + std::to_string(robot_.dof()) + " joints");
}

void ArmAnimation::start(RunSetup& setup) {
  log_name_ = setup.log_name;
  out_dir_ = setup.out_dir;
  recorded_ = 0;
  frames_ = 0;
  if (!out_dir_) return;
  if (format_ != "html") gnuplot_ = visual::require_program("gnuplot", "gnuplot-nox", "the ArmAnimation '" + setup.log_name + "'");
  if (format_ == "mp4") ffmpeg_ = visual::require_program("ffmpeg", "ffmpeg", "the ArmAnimation '" + setup.log_name + "' as mp4");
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
  render(*out_dir_, end.files_written);
}

void ArmAnimation::pose(robot::Kinematics& kin, const Eigen::VectorXd& q, std::vector<Eigen::Vector3d>& path,
                        std::vector<std::pair<Eigen::Vector3d, int>>& joints) const {
  const int n = robot_.dof();
  const bool modified = robot_.convention != robot::Convention::Standard;  // axis joints too: on frame i
  kin.update(q);
  // The arm: base frame, then each joint's elbow (where the DH transform turns a corner) and
  // frame origin, then the tool.
  path.assign(1, kin.frame(0).translation());
  joints.clear();
  for (int i = 1; i <= n; ++i) {
    const auto& prev = kin.frame(i - 1);
    const robot::Joint& joint = robot_.joints[i - 1];
    const int marker = joint.type == robot::JointType::Prismatic ? 5 : 7;
    if (!modified) {
      joints.emplace_back(prev.translation(), marker);
      const double d = robot::joint_d(joint, q[i - 1]);
      if (std::abs(d) > 1e-12 && std::abs(joint.a) > 1e-12)
        path.push_back(prev.translation() + d * prev.linear().col(2));
    } else {
      if (std::abs(joint.a) > 1e-12 && std::abs(robot::joint_d(joint, q[i - 1])) > 1e-12)
        path.push_back(prev.translation() + joint.a * prev.linear().col(0));
      joints.emplace_back(kin.frame(i).translation(), marker);
    }
    path.push_back(kin.frame(i).translation());
  }
  path.push_back(kin.frame(n + 1).translation());
}

Json ArmAnimation::viewer_data() const {
  if (recorded_ == 0) return nullptr;
  const int n = robot_.dof();
  robot::Kinematics kin(robot_);
  // Positions to 0.01 mm, joint values to 6 digits: the page stays small, the picture exact.
  auto mm = [](double v) { return std::round(v * 1e5) / 1e5; };
  auto put = [&](Json& list, const Eigen::Vector3d& p) {
    for (int k = 0; k < 3; ++k) list.push_back(mm(p[k]));
  };
  Json t = Json::array(), q = Json::array(), links = Json::array(), joints = Json::array(), ee = Json::array();
  std::vector<Eigen::Vector3d> path;
  std::vector<std::pair<Eigen::Vector3d, int>> marks;
  Eigen::VectorXd qj(n);
  for (long j = 0; j < recorded_; ++j) {
    for (int i = 0; i < n; ++i) qj[i] = q_[j * n + i];
    pose(kin, qj, path, marks);
    t.push_back(std::round(t_[j] * 1e6) / 1e6);
    Json qrow = Json::array();
    for (int i = 0; i < n; ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", qj[i]);
      qrow.push_back(std::strtod(buf, nullptr));
    }
    q.push_back(std::move(qrow));
    Json l = Json::array(), m = Json::array();
    for (const auto& p : path) put(l, p);
    for (const auto& [p, marker] : marks) put(m, p);
    links.push_back(std::move(l));
    joints.push_back(std::move(m));
    put(ee, kin.frame(n + 1).translation());
  }
  Json types = Json::array();
  for (const auto& joint : robot_.joints) types.push_back(joint.type == robot::JointType::Prismatic ? "prismatic" : "revolute");
  Json base = Json::array();
  const Eigen::Vector3d b = robot_.base.translation();
  put(base, Eigen::Vector3d(b.x(), b.y(), 0.0));
  put(base, b);
  Json desired = Json::array();
  const std::size_t rows = desired_.size() / 3;
  const std::size_t stride = std::max<std::size_t>(1, (rows + 1999) / 2000);
  for (std::size_t k = 0; k < rows; k += stride) put(desired, Eigen::Vector3d(desired_[3 * k], desired_[3 * k + 1], desired_[3 * k + 2]));
  if (rows > 0 && (rows - 1) % stride != 0)
    put(desired, Eigen::Vector3d(desired_[3 * rows - 3], desired_[3 * rows - 2], desired_[3 * rows - 1]));
  return Json{{"name", log_name_},     {"robot", robot_.name}, {"fps", fps_},       {"trace", trace_},
              {"joint_types", types},  {"t", t},               {"q", q},            {"links", links},
              {"joints", joints},      {"ee", ee},             {"base", base},      {"desired", desired}};
}

void ArmAnimation::render(const fs::path& out_dir, std::vector<fs::path>* written) const {
  const int n = robot_.dof();
  if (format_ == "html") {
    const fs::path file = out_dir / (log_name_ + ".html");
    report::write_arm_viewer(viewer_data(), file);
    if (written) written->push_back(file);
    return;
  }
  robot::Kinematics kin(robot_);
  visual::TempDir tmp;
  fs::create_directories(out_dir);

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  auto grow = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };

  std::ofstream arm(tmp.path() / "arm.dat"), ee(tmp.path() / "ee.dat"), base(tmp.path() / "base.dat");
  arm.precision(9);
  ee.precision(9);
  auto put = [](std::ofstream& f, const Eigen::Vector3d& p) { f << p.x() << ' ' << p.y() << ' ' << p.z(); };
  bool has_revolute = false, has_prismatic = false;
  for (const auto& joint : robot_.joints) (joint.type == robot::JointType::Prismatic ? has_prismatic : has_revolute) = true;
  const int blocks_per_frame = 1 + has_revolute + has_prismatic;
  Eigen::VectorXd q(n);
  for (long j = 0; j < recorded_; ++j) {
    for (int i = 0; i < n; ++i) q[i] = q_[j * n + i];
    std::vector<Eigen::Vector3d> path;
    std::vector<std::pair<Eigen::Vector3d, int>> joints;
    pose(kin, q, path, joints);
    for (const auto& p : path) {
      put(arm, p);
      arm << '\n';
      grow(p);
    }
    arm << "\n\n";
    // Then a block of revolute joints and one of prismatic joints, each only if the robot has any
    // (gnuplot reads several blank lines as one separator, so an empty block would shift indices).
    for (const int kind : {7, 5}) {
      if (!(kind == 7 ? has_revolute : has_prismatic)) continue;
      for (const auto& [p, marker] : joints)
        if (marker == kind) {
          put(arm, p);
          arm << '\n';
        }
      arm << "\n\n";
    }
    put(ee, kin.frame(n + 1).translation());
    ee << '\n';
  }
  // The base column: from the floor under the base frame up to it.
  const Eigen::Vector3d b = robot_.base.translation();
  const Eigen::Vector3d foot(b.x(), b.y(), 0.0);
  put(base, foot);
  base << '\n';
  put(base, b);
  base << '\n';
  grow(foot);
  grow(b);
  arm.close();
  ee.close();
  base.close();
  {
    std::ofstream desired(tmp.path() / "desired.dat");
    desired.precision(9);
    // Redrawn in every frame: at most ~600 points (the last one kept), the path's shape stays.
    const std::size_t rows = desired_.size() / 3;
    const std::size_t stride = std::max<std::size_t>(1, (rows + 599) / 600);
    std::vector<std::size_t> keep;
    for (std::size_t k = 0; k < rows; k += stride) keep.push_back(k);
    if (rows > 0 && keep.back() != rows - 1) keep.push_back(rows - 1);
    for (const std::size_t k : keep) {
      const std::size_t r = 3 * k;
      const Eigen::Vector3d p(desired_[r], desired_[r + 1], desired_[r + 2]);
      put(desired, p);
      desired << '\n';
      grow(p);
    }
  }
  // Fixed, equal ranges around everything drawn, the floor included.
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double half = std::max(0.25, 0.55 * (hi - lo).maxCoeff());
  Eigen::Vector3d rlo = centre.array() - half, rhi = centre.array() + half;
  const double zlo = std::min(0.0, lo.z()) - 0.05 * half;  // the floor sits at the bottom, or inside
  rhi.z() = std::max(hi.z() + 0.05 * half, zlo + 0.5 * half);  // flat for a planar arm
  rlo.z() = zlo;
  {
    std::ofstream floor(tmp.path() / "floor.dat");
    const int lines = 8;
    for (int i = 0; i <= lines; ++i) {
      const double x = rlo.x() + (rhi.x() - rlo.x()) * i / lines;
      floor << x << ' ' << rlo.y() << " 0\n" << x << ' ' << rhi.y() << " 0\n\n\n";
      const double y = rlo.y() + (rhi.y() - rlo.y()) * i / lines;
      floor << rlo.x() << ' ' << y << " 0\n" << rhi.x() << ' ' << y << " 0\n\n\n";
    }
  }

  const fs::path target = fs::absolute(out_dir / (log_name_ + "." + format_));
  std::ofstream script(tmp.path() / "anim.gp");
  script << "# drawn by blockrun for " << log_name_ << "\n";
  if (format_ == "gif") {
    const int delay = std::max(1, static_cast<int>(std::lround(100.0 / fps_)));
    script << "set terminal gif animate delay " << delay << " loop 0 size " << width_ << "," << height_
           << " font 'DejaVuSans,10' noenhanced\n";
    script << "set output " << visual::gnuplot_string(target.string()) << "\n";
  } else {
    script << "set terminal pngcairo size " << width_ << "," << height_ << " font 'DejaVu Sans,10' noenhanced\n";
  }
  script << "set view " << view_rot_x_ << "," << view_rot_z_ << "\nset view equal xyz\n"
         << "set xrange [" << rlo.x() << ":" << rhi.x() << "]\nset yrange [" << rlo.y() << ":" << rhi.y() << "]\n"
         << "set zrange [" << rlo.z() << ":" << rhi.z() << "]\nset xyplane at " << rlo.z() << "\n"
         << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate parallel\n"
         << "set xtics 0.5 offset 0,-0.5\nset ytics 0.5\nset ztics 0.5\nset tics font ',9'\n"
         << "set key at screen 0.01, 0.99 left top Left reverse samplen 2 spacing 0.9 font ',8'\nset border 4095 lc rgb '#b0b0b0'\n";
  const std::string robot_name = robot_.name.empty() ? "arm" : robot_.name;
  for (long j = 0; j < recorded_; ++j) {
    if (format_ != "gif") {
      char name[32];
      std::snprintf(name, sizeof name, "frame%05ld.png", j);
      script << "set output '" << name << "'\n";
    }
    char title[160];
    std::snprintf(title, sizeof title, "%s (%s)   t = %.2f s", name_.c_str(), robot_name.c_str(), t_[j]);
    script << "set title " << visual::gnuplot_string(title) << "\n";
    script << "splot 'floor.dat' with lines lc rgb '#d0d0d0' lw 1 notitle"
           << ", 'base.dat' with lines lc rgb '#707070' lw 10 title 'base'";
    if (!desired_.empty()) script << ", 'desired.dat' with lines dt 2 lw 2 lc rgb '#2ca02c' title 'desired path'";
    if (trace_ && j > 0)
      script << ", 'ee.dat' every ::0::" << j << " with lines lw 2 lc rgb '#d62728' title 'end-effector path'";
    long index = blocks_per_frame * j;
    script << ", 'arm.dat' index " << index++ << " with lines lw 5 lc rgb '#1f4e9a' title 'links'";
    if (has_revolute)
      script << ", 'arm.dat' index " << index++ << " with points pt 7 ps 1.6 lc rgb '#000000' title 'revolute joints'";
    if (has_prismatic)
      script << ", 'arm.dat' index " << index++ << " with points pt 5 ps 1.6 lc rgb '#000000' title 'prismatic joints'";
    script << ", 'ee.dat' every ::" << j << "::" << j << " with points pt 6 ps 2 lc rgb '#d62728' notitle\n";
  }
  script << "unset output\n";
  script.close();
  const std::string what = "the ArmAnimation '" + log_name_ + "'";
  visual::run_program(gnuplot_, {"anim.gp"}, tmp.path(), what);
  if (format_ == "mp4") {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", fps_);
    visual::run_program(ffmpeg_,
                        {"-y", "-loglevel", "error", "-framerate", rate, "-i", "frame%05d.png", "-vf",
                         "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", target.string()},
                        tmp.path(), what);
  }
  if (written) written->push_back(out_dir / (log_name_ + "." + format_));
}

}  // namespace blockrun::blocks
