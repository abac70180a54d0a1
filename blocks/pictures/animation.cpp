// The arm drawn frame by frame. What does not move (the box, the floor, tics, labels, legend, the
// base column and the desired path) is drawn once; the end effector's path grows on a layer of
// its own, one segment a frame; each frame copies that layer and draws the arm and the title on
// it. The whole picture is a few inks on white, so a palette of ramps from white to each ink
// keeps its antialiased edges in 256 colours.
#include "blocks/pictures/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "blocks/pictures/gif.hpp"
#include "blocks/pictures/external_programs.hpp"
#include "blocks/pictures/raster.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

namespace {

const Rgb kPaper = rgb(0xffffff);
const Rgb kText = rgb(0x202020);
const Rgb kBox = rgb(0xb0b0b0);
const Rgb kFloor = rgb(0xd0d0d0);
const Rgb kBase = rgb(0x707070);
const Rgb kDesired = rgb(0x2ca02c);
const Rgb kTrace = rgb(0xd62728);
const Rgb kLinks = rgb(0x1f4e9a);
const Rgb kJoints = rgb(0x000000);

constexpr double kLinkWidth = 5, kBaseWidth = 9, kPathWidth = 2, kJointRadius = 5;

// Equal ranges around everything drawn, the floor z = 0 included: the view does not jump.
struct ViewBox {
  Eigen::Vector3d lo, hi;
};

ViewBox view_box(const ArmMotion& motion) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto grow = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const ArmPose& pose : motion.poses)
    for (const auto& p : pose.links) grow(p);
  for (const auto& p : motion.desired) grow(p);
  grow(motion.base_foot);
  grow(motion.base);
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double half = std::max(0.25, 0.55 * (hi - lo).maxCoeff());
  ViewBox box{centre.array() - half, centre.array() + half};
  box.lo.z() = std::min(0.0, lo.z()) - 0.05 * half;                   // the floor at the bottom, or inside
  box.hi.z() = std::max(hi.z() + 0.05 * half, box.lo.z() + 0.5 * half);  // flat for a planar arm
  return box;
}

// 1, 2 or 5 times a power of ten, near `span` / 3.
double tic_step(double span) {
  const double rough = span / 3;
  const double power = std::pow(10.0, std::floor(std::log10(rough)));
  const double m = rough / power;
  return power * (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10);
}

std::string tic_label(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// gnuplot's `set view rot_x, rot_z` (rotate about z, then about the screen's x axis), scaled so
// the view box fills the picture, y down.
class Projection {
 public:
  Projection(const ViewBox& box, const AnimationStyle& style) {
    const double rz = style.view_rot_z * M_PI / 180, rx = style.view_rot_x * M_PI / 180;
    Eigen::Matrix3d z_turn, x_turn;  // gnuplot's matrices, applied to row vectors
    z_turn << std::cos(rz), -std::sin(rz), 0, std::sin(rz), std::cos(rz), 0, 0, 0, 1;
    x_turn << 1, 0, 0, 0, std::cos(rx), -std::sin(rx), 0, std::sin(rx), std::cos(rx);
    turn_ = (z_turn * x_turn).transpose();
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p((corner & 1 ? box.hi : box.lo).x(), (corner & 2 ? box.hi : box.lo).y(),
                              (corner & 4 ? box.hi : box.lo).z());
      const Eigen::Vector3d r = turn_ * p;
      lo = lo.cwiseMin(r.head<2>());
      hi = hi.cwiseMax(r.head<2>());
    }
    const double left = 60, right = 40, top = 36, bottom = 44;  // room for the title, tics and labels
    scale_ = std::min((style.width - left - right) / (hi.x() - lo.x()), (style.height - top - bottom) / (hi.y() - lo.y()));
    const Eigen::Vector2d middle = (lo + hi) / 2;
    offset_ = Eigen::Vector2d(left + (style.width - left - right) / 2 - scale_ * middle.x(),
                              top + (style.height - top - bottom) / 2 + scale_ * middle.y());
  }
  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d r = turn_ * p;
    return {offset_.x() + scale_ * r.x(), offset_.y() - scale_ * r.y()};
  }
  std::vector<Eigen::Vector2d> operator()(const std::vector<Eigen::Vector3d>& points) const {
    std::vector<Eigen::Vector2d> out;
    out.reserve(points.size());
    for (const auto& p : points) out.push_back((*this)(p));
    return out;
  }

 private:
  Eigen::Matrix3d turn_;
  double scale_ = 1;
  Eigen::Vector2d offset_;
};

class ArmScene {
 public:
  ArmScene(const ArmMotion& motion, const AnimationStyle& style)
      : motion_(motion),
        box_(view_box(motion)),
        project_(box_, style),
        font_file_(require_sans_font("the ArmAnimation '" + motion.name + "'")),
        small_(font_file_, 11),
        normal_(font_file_, 12),
        title_font_(font_file_, 14),
        layer_(style.width, style.height, kPaper) {
    draw_box();
    draw_floor();
    draw_tics();
    layer_.line(project_(motion_.base_foot), project_(motion_.base), kBaseWidth, kBase);
    if (!motion_.desired.empty()) layer_.dashed_polyline(project_(motion_.desired), kPathWidth, 7, 5, kDesired);
    draw_legend();
  }

  static std::vector<Rgb> inks() { return {kText, kBox, kFloor, kBase, kDesired, kTrace, kLinks}; }

  // Frame j: the end effector's path up to pose j, the arm at pose j and its time. Frames come
  // in order.
  Canvas frame(std::size_t j) {
    add_path_segment(j);
    Canvas canvas = layer_;
    canvas.forget_drawn();
    draw_moving_parts(canvas, j);
    return canvas;
  }

  // The same frame in the palette's colours. Only what changed since the frame before (the
  // path's new segment, the arm, the title) is drawn again and looked up in the palette.
  const IndexedFrame& indexed_frame(std::size_t j, Palette& palette) {
    if (layer_indexed_.empty()) {
      layer_indexed_ = palette.indexed(layer_);
      layer_.forget_drawn();
      scratch_ = layer_;
    }
    add_path_segment(j);
    palette.index_drawn(layer_, layer_indexed_);
    scratch_.restore(layer_, scratch_.drawn());  // the frame before's arm and title wiped out
    scratch_.restore(layer_, layer_.drawn());
    layer_.forget_drawn();
    scratch_.forget_drawn();
    draw_moving_parts(scratch_, j);
    frame_indexed_ = layer_indexed_;
    palette.index_drawn(scratch_, frame_indexed_);
    return frame_indexed_;
  }

 private:
  void add_path_segment(std::size_t j) {
    if (motion_.trace && j > 0)
      layer_.line(project_(motion_.poses[j - 1].end_effector), project_(motion_.poses[j].end_effector), kPathWidth, kTrace);
  }

  void draw_moving_parts(Canvas& canvas, std::size_t j) {
    const ArmPose& pose = motion_.poses[j];
    canvas.polyline(project_(pose.links), kLinkWidth, kLinks);
    for (std::size_t i = 0; i < pose.joints.size(); ++i) {
      const bool prismatic = i < motion_.prismatic.size() && motion_.prismatic[i];
      if (prismatic) canvas.square(project_(pose.joints[i]), kJointRadius - 0.5, kJoints);
      else canvas.disc(project_(pose.joints[i]), kJointRadius, kJoints);
    }
    canvas.ring(project_(pose.end_effector), 7, 1.5, kTrace);
    char title[200];
    std::snprintf(title, sizeof title, "%s (%s)   t = %.2f s", motion_.block.c_str(),
                  motion_.robot.empty() ? "arm" : motion_.robot.c_str(), pose.t);
    title_font_.draw(canvas, canvas.width() / 2.0, 22, title, kText, Font::Align::Centre);
  }

  Eigen::Vector3d corner(int x, int y, int z) const {
    return {(x ? box_.hi : box_.lo).x(), (y ? box_.hi : box_.lo).y(), (z ? box_.hi : box_.lo).z()};
  }

  // The twelve edges of the box (gnuplot's `set border 4095`).
  void draw_box() {
    for (int a = 0; a < 8; ++a)
      for (int bit : {1, 2, 4})
        if (!(a & bit)) {
          const int b = a | bit;
          layer_.line(project_(corner(a & 1, a & 2, a & 4)), project_(corner(b & 1, b & 2, b & 4)), 1, kBox);
        }
  }

  // A grid on z = 0 over the box, 8 squares a side.
  void draw_floor() {
    const int lines = 8;
    for (int i = 0; i <= lines; ++i) {
      const double x = box_.lo.x() + (box_.hi.x() - box_.lo.x()) * i / lines;
      const double y = box_.lo.y() + (box_.hi.y() - box_.lo.y()) * i / lines;
      layer_.line(project_(Eigen::Vector3d(x, box_.lo.y(), 0)), project_(Eigen::Vector3d(x, box_.hi.y(), 0)), 1, kFloor);
      layer_.line(project_(Eigen::Vector3d(box_.lo.x(), y, 0)), project_(Eigen::Vector3d(box_.hi.x(), y, 0)), 1, kFloor);
    }
  }

  // Tics and labels of one axis along the edge from `from` to `to` (points of the box), written
  // on the side `outward` (a screen direction, unit length).
  void draw_axis(int axis, const Eigen::Vector3d& from, const Eigen::Vector3d& to, Eigen::Vector2d outward,
                 const std::string& label, double step) {
    const double lo = from[axis], hi = to[axis];
    int widest = 0;
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k) {
      Eigen::Vector3d p = from;
      p[axis] = k * step;
      const Eigen::Vector2d at = project_(p);
      layer_.line(at, at + 4 * outward, 1, kBox);
      const Eigen::Vector2d text = at + 16 * outward;
      const Font::Align align = outward.x() < -0.5 ? Font::Align::Right : outward.x() > 0.5 ? Font::Align::Left : Font::Align::Centre;
      const std::string tic = tic_label(k * step, step);
      normal_.draw(layer_, text.x(), text.y() + normal_.ascent() / 2.0 - 1, tic, kText, align);
      widest = std::max(widest, normal_.text_width(tic));
    }
    // The axis label beyond the middle of the tic labels (z: above the axis, its tics being
    // written beside it), inside the picture.
    const double across = std::abs(outward.x());
    const double half_label = normal_.text_width(label) / 2.0;
    Eigen::Vector2d at = axis == 2 ? Eigen::Vector2d(project_(to) + Eigen::Vector2d(0, -12))
                                      : Eigen::Vector2d((project_(from) + project_(to)) / 2 +
                                                        (24 + across * (widest + half_label) + normal_.ascent()) * outward);
    at.x() = std::clamp(at.x(), half_label + 2, layer_.width() - half_label - 2);
    normal_.draw(layer_, at.x(), at.y() + normal_.ascent() / 2.0, label, kText, Font::Align::Centre);
  }

  // x tics along the bottom edge nearer the bottom of the picture, y tics likewise, z tics on
  // the leftmost vertical edge.
  void draw_tics() {
    const double step = tic_step(box_.hi.x() - box_.lo.x());
    auto lower = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return project_(a).y() > project_(b).y(); };
    auto away = [&](const Eigen::Vector3d& edge, const Eigen::Vector3d& opposite) {
      const Eigen::Vector2d d = project_(edge) - project_(opposite);
      return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(0, 1);
    };
    const int xy = lower(corner(0, 0, 0) + corner(1, 0, 0), corner(0, 1, 0) + corner(1, 1, 0)) ? 0 : 1;
    draw_axis(0, corner(0, xy, 0), corner(1, xy, 0), away(corner(0, xy, 0), corner(0, 1 - xy, 0)), "x [m]", step);
    const int yx = lower(corner(0, 0, 0) + corner(0, 1, 0), corner(1, 0, 0) + corner(1, 1, 0)) ? 0 : 1;
    draw_axis(1, corner(yx, 0, 0), corner(yx, 1, 0), away(corner(yx, 0, 0), corner(1 - yx, 0, 0)), "y [m]", step);
    int left = 0;
    for (int c = 1; c < 4; ++c)
      if (project_(corner(c & 1, c & 2, 0)).x() < project_(corner(left & 1, left & 2, 0)).x()) left = c;
    draw_axis(2, corner(left & 1, left & 2, 0), corner(left & 1, left & 2, 1), Eigen::Vector2d(-1, 0), "z [m]", step);
  }

  void draw_legend() {
    double y = 16;
    auto entry = [&](const std::string& text, auto sample) {
      sample(Eigen::Vector2d(12, y - 4), Eigen::Vector2d(36, y - 4));
      small_.draw(layer_, 42, y, text, kText);
      y += 15;
    };
    entry("base", [&](auto a, auto b) { layer_.line(a, b, kBaseWidth - 3, kBase); });
    if (!motion_.desired.empty())
      entry("desired path", [&](auto a, auto b) { layer_.dashed_polyline({a, b}, kPathWidth, 7, 5, kDesired); });
    if (motion_.trace) entry("end-effector path", [&](auto a, auto b) { layer_.line(a, b, kPathWidth, kTrace); });
    entry("links", [&](auto a, auto b) { layer_.line(a, b, kLinkWidth, kLinks); });
    const bool any_prismatic = std::find(motion_.prismatic.begin(), motion_.prismatic.end(), true) != motion_.prismatic.end();
    const bool any_revolute = std::find(motion_.prismatic.begin(), motion_.prismatic.end(), false) != motion_.prismatic.end();
    if (any_revolute) entry("revolute joints", [&](auto a, auto b) { layer_.disc((a + b) / 2, kJointRadius, kJoints); });
    if (any_prismatic)
      entry("prismatic joints", [&](auto a, auto b) { layer_.square((a + b) / 2, kJointRadius - 0.5, kJoints); });
  }

  const ArmMotion& motion_;
  ViewBox box_;
  Projection project_;
  fs::path font_file_;
  Font small_, normal_, title_font_;
  Canvas layer_;  // what does not move, and the end effector's path so far
  Canvas scratch_ = layer_;  // the frame being drawn: the layer plus the moving parts
  IndexedFrame layer_indexed_, frame_indexed_;
};

}  // namespace

void write_gif(const ArmMotion& motion, const AnimationStyle& style, const fs::path& file) {
  if (motion.poses.empty()) return;
  ArmScene scene(motion, style);
  Palette palette(kPaper, ArmScene::inks());
  GifWriter gif(file, style.width, style.height, palette.colours());
  const int delay = std::max(1, static_cast<int>(std::lround(100.0 / motion.fps)));
  for (std::size_t j = 0; j < motion.poses.size(); ++j) gif.add_frame(scene.indexed_frame(j, palette), delay);
  gif.finish();
}

void write_mp4(const ArmMotion& motion, const AnimationStyle& style, const fs::path& ffmpeg, const fs::path& file) {
  if (motion.poses.empty()) return;
  ArmScene scene(motion, style);
  char rate[32], size[32];
  std::snprintf(rate, sizeof rate, "%g", motion.fps);
  std::snprintf(size, sizeof size, "%dx%d", style.width, style.height);
  TempDir tmp;
  // A canvas's pixels are cairo's RGB24, in memory B, G, R and a spare byte: ffmpeg's bgr0.
  pipe_to_program(ffmpeg,
                  {"-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "bgr0", "-s", size, "-framerate", rate, "-i",
                   "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                   fs::absolute(file).string()},
                  tmp.path(), "the ArmAnimation '" + motion.name + "'", [&](std::FILE* in) {
                    for (std::size_t j = 0; j < motion.poses.size(); ++j) {
                      const Canvas canvas = scene.frame(j);
                      for (int y = 0; y < canvas.height(); ++y) std::fwrite(canvas.row(y), 4, canvas.width(), in);
                    }
                  });
}

}  // namespace blockrun::pictures
