#include "blocks/pictures/raster.hpp"

#include <cairo-ft.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/error.hpp"
#include "engine/io/shared_library.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

Rgb rgb(std::uint32_t hex) {
  return {static_cast<std::uint8_t>(hex >> 16), static_cast<std::uint8_t>(hex >> 8), static_cast<std::uint8_t>(hex)};
}

namespace {

// cairo is opened when a picture is first drawn, not linked: it brings the X11 libraries, whose
// loading took 2.5 ms of every run (`blockrun --list-blocks`: 7 ms, 10 ms with cairo linked),
// also of the many that draw no animation. The functions used, named once for the table's
// members and for binding them.
#define BLOCKRUN_CAIRO_FUNCTIONS(X)                                                                         \
  X(arc) X(create) X(destroy) X(fill) X(fill_extents) X(font_face_destroy) X(font_options_create)            \
  X(font_options_destroy) X(font_options_set_antialias) X(font_options_set_hint_metrics)                    \
  X(font_options_set_hint_style) X(ft_font_face_create_for_ft_face) X(image_surface_create)                  \
  X(image_surface_get_data) X(image_surface_get_stride) X(line_to) X(move_to) X(new_sub_path) X(paint)       \
  X(rectangle) X(scaled_font_create) X(scaled_font_destroy) X(scaled_font_extents) X(scaled_font_status)     \
  X(scaled_font_text_extents) X(set_dash) X(set_line_cap) X(set_line_join) X(set_line_width)                \
  X(set_scaled_font) X(set_source_rgb) X(show_text) X(status_to_string) X(stroke) X(stroke_extents)         \
  X(surface_destroy) X(surface_flush) X(surface_mark_dirty) X(surface_status)

struct CairoLibrary {
#define BLOCKRUN_CAIRO_MEMBER(name) decltype(&cairo_##name) name;
  BLOCKRUN_CAIRO_FUNCTIONS(BLOCKRUN_CAIRO_MEMBER)
#undef BLOCKRUN_CAIRO_MEMBER
};

const CairoLibrary& cairo() {
  static const CairoLibrary c = [] {
    const SharedLibrary library(BLOCKRUN_CAIRO_LIBRARY, "cairo, the drawing library",
                                "install it (tools/install-deps.sh: libcairo2-dev)");
    CairoLibrary c{};
#define BLOCKRUN_CAIRO_BIND(name) library.bind(c.name, "cairo_" #name);
    BLOCKRUN_CAIRO_FUNCTIONS(BLOCKRUN_CAIRO_BIND)
#undef BLOCKRUN_CAIRO_BIND
    return c;
  }();
  return c;
}
#undef BLOCKRUN_CAIRO_FUNCTIONS

void set_ink(cairo_t* cr, Rgb ink) { cairo().set_source_rgb(cr, ink.r / 255.0, ink.g / 255.0, ink.b / 255.0); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shapes

struct Canvas::Cairo {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  std::uint8_t* data = nullptr;
  int stride = 0;

  Cairo(int width, int height) {
    const CairoLibrary& c = cairo();
    surface = c.image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    if (c.surface_status(surface) != CAIRO_STATUS_SUCCESS) {
      const std::string why = c.status_to_string(c.surface_status(surface));
      c.surface_destroy(surface);
      throw Error("cannot make a picture of " + std::to_string(width) + " x " + std::to_string(height) + " pixels: " + why);
    }
    cr = c.create(surface);
    c.set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    c.set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    data = c.image_surface_get_data(surface);
    stride = c.image_surface_get_stride(surface);
  }
  ~Cairo() {
    cairo().destroy(cr);
    cairo().surface_destroy(surface);
  }
  Cairo(const Cairo&) = delete;
  Cairo& operator=(const Cairo&) = delete;
  std::uint32_t* row(int y) const { return reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride); }
};

Canvas::Canvas(int width, int height, Rgb paper)
    : width_(width), height_(height), cairo_(std::make_unique<Cairo>(width, height)) {
  set_ink(cairo_->cr, paper);
  cairo().paint(cairo_->cr);
  forget_drawn();
}

Canvas::Canvas(const Canvas& other)
    : width_(other.width_), height_(other.height_), cairo_(std::make_unique<Cairo>(other.width_, other.height_)),
      drawn_(other.drawn_) {
  restore(other, Area{0, 0, width_ - 1, height_ - 1});
}

Canvas& Canvas::operator=(const Canvas& other) {
  if (this == &other) return *this;
  if (width_ != other.width_ || height_ != other.height_) {
    width_ = other.width_;
    height_ = other.height_;
    cairo_ = std::make_unique<Cairo>(width_, height_);
  }
  restore(other, Area{0, 0, width_ - 1, height_ - 1});
  drawn_ = other.drawn_;
  return *this;
}

Canvas::~Canvas() = default;

const std::uint32_t* Canvas::row(int y) const {
  cairo().surface_flush(cairo_->surface);
  return cairo_->row(y);
}

void Canvas::restore(const Canvas& other, Area area) {
  if (area.x1 < area.x0 || area.y1 < area.y0) return;
  const CairoLibrary& c = cairo();
  c.surface_flush(cairo_->surface);
  c.surface_flush(other.cairo_->surface);
  const std::size_t bytes = sizeof(std::uint32_t) * static_cast<std::size_t>(area.x1 - area.x0 + 1);
  for (int y = area.y0; y <= area.y1; ++y) std::memcpy(cairo_->row(y) + area.x0, other.cairo_->row(y) + area.x0, bytes);
  c.surface_mark_dirty(cairo_->surface);
}

void Canvas::mark_drawn(double x0, double y0, double x1, double y1) {
  if (!(x1 >= x0 && y1 >= y0)) return;  // nothing, or NaN
  // The pixels the box touches, and one more each side for the antialiased edge.
  const int px0 = std::max(0, static_cast<int>(std::floor(x0)) - 1);
  const int py0 = std::max(0, static_cast<int>(std::floor(y0)) - 1);
  const int px1 = std::min(width_ - 1, static_cast<int>(std::ceil(x1)));
  const int py1 = std::min(height_ - 1, static_cast<int>(std::ceil(y1)));
  if (px1 < px0 || py1 < py0) return;
  drawn_.x0 = std::min(drawn_.x0, px0);
  drawn_.y0 = std::min(drawn_.y0, py0);
  drawn_.x1 = std::max(drawn_.x1, px1);
  drawn_.y1 = std::max(drawn_.y1, py1);
}

void Canvas::stroke_path(double thickness, Rgb ink) {
  const CairoLibrary& c = cairo();
  c.set_line_width(cairo_->cr, thickness);
  set_ink(cairo_->cr, ink);
  double x0, y0, x1, y1;
  c.stroke_extents(cairo_->cr, &x0, &y0, &x1, &y1);
  mark_drawn(x0, y0, x1, y1);
  c.stroke(cairo_->cr);
}

void Canvas::fill_path(Rgb ink) {
  const CairoLibrary& c = cairo();
  set_ink(cairo_->cr, ink);
  double x0, y0, x1, y1;
  c.fill_extents(cairo_->cr, &x0, &y0, &x1, &y1);
  mark_drawn(x0, y0, x1, y1);
  c.fill(cairo_->cr);
}

void Canvas::line(Eigen::Vector2d a, Eigen::Vector2d b, double thickness, Rgb ink) { polyline({a, b}, thickness, ink); }

void Canvas::polyline(const std::vector<Eigen::Vector2d>& points, double thickness, Rgb ink) {
  if (points.empty()) return;
  const CairoLibrary& c = cairo();
  c.move_to(cairo_->cr, points[0].x(), points[0].y());
  for (std::size_t i = 1; i < points.size(); ++i) c.line_to(cairo_->cr, points[i].x(), points[i].y());
  stroke_path(thickness, ink);
}

void Canvas::dashed_polyline(const std::vector<Eigen::Vector2d>& points, double thickness, double dash, double gap,
                             Rgb ink) {
  const double pattern[] = {dash, gap};
  cairo().set_dash(cairo_->cr, pattern, 2, 0);
  polyline(points, thickness, ink);
  cairo().set_dash(cairo_->cr, nullptr, 0, 0);
}

void Canvas::disc(Eigen::Vector2d centre, double radius, Rgb ink) {
  cairo().new_sub_path(cairo_->cr);
  cairo().arc(cairo_->cr, centre.x(), centre.y(), radius, 0, 2 * M_PI);
  fill_path(ink);
}

void Canvas::ring(Eigen::Vector2d centre, double radius, double thickness, Rgb ink) {
  cairo().new_sub_path(cairo_->cr);
  cairo().arc(cairo_->cr, centre.x(), centre.y(), radius, 0, 2 * M_PI);
  stroke_path(thickness, ink);
}

void Canvas::square(Eigen::Vector2d centre, double half_side, Rgb ink) {
  cairo().rectangle(cairo_->cr, centre.x() - half_side, centre.y() - half_side, 2 * half_side, 2 * half_side);
  fill_path(ink);
}

// ---------------------------------------------------------------------------------------------
// Text

struct Font::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  cairo_font_face_t* font = nullptr;
  cairo_scaled_font_t* scaled = nullptr;
  ~Face() {
    if (scaled) cairo().scaled_font_destroy(scaled);
    if (font) cairo().font_face_destroy(font);
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

Font::Font(const fs::path& file, int pixel_size) : face_(std::make_unique<Face>()) {
  const CairoLibrary& c = cairo();
  if (FT_Init_FreeType(&face_->library) != 0) throw Error("cannot start FreeType");
  if (FT_New_Face(face_->library, file.c_str(), 0, &face_->face) != 0)
    throw Error("cannot read the font " + file.string(), {}, "install it with `apt-get install fonts-dejavu-core`");
  face_->font = c.ft_font_face_create_for_ft_face(face_->face, 0);
  // An em of `pixel_size` pixels, grey antialiasing, outlines hinted lightly and advances in whole
  // pixels (FreeType's FT_LOAD_TARGET_LIGHT).
  const double size = pixel_size;
  const cairo_matrix_t em{size, 0, 0, size, 0, 0}, identity{1, 0, 0, 1, 0, 0};
  cairo_font_options_t* options = c.font_options_create();
  c.font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  c.font_options_set_hint_style(options, CAIRO_HINT_STYLE_SLIGHT);
  c.font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_ON);
  face_->scaled = c.scaled_font_create(face_->font, &em, &identity, options);
  c.font_options_destroy(options);
  if (c.scaled_font_status(face_->scaled) != CAIRO_STATUS_SUCCESS)
    throw Error("cannot use the font " + file.string() + ": " + c.status_to_string(c.scaled_font_status(face_->scaled)));
  cairo_font_extents_t extents;
  c.scaled_font_extents(face_->scaled, &extents);
  ascent_ = static_cast<int>(extents.ascent);
}

Font::~Font() = default;

int Font::text_width(const std::string& text) {
  cairo_text_extents_t extents;
  cairo().scaled_font_text_extents(face_->scaled, text.c_str(), &extents);
  return static_cast<int>(std::lround(extents.x_advance));
}

void Font::draw(Canvas& canvas, double x, double y, const std::string& text, Rgb ink, Align align) {
  const CairoLibrary& c = cairo();
  cairo_text_extents_t extents;
  c.scaled_font_text_extents(face_->scaled, text.c_str(), &extents);
  const int width = static_cast<int>(std::lround(extents.x_advance));
  int pen = static_cast<int>(std::lround(x));
  if (align == Align::Centre) pen -= width / 2;
  if (align == Align::Right) pen -= width;
  const int baseline = static_cast<int>(std::lround(y));
  cairo_t* cr = canvas.cairo_->cr;
  c.set_scaled_font(cr, face_->scaled);
  set_ink(cr, ink);
  c.move_to(cr, pen, baseline);
  c.show_text(cr, text.c_str());
  canvas.mark_drawn(pen + extents.x_bearing, baseline + extents.y_bearing, pen + extents.x_bearing + extents.width,
                    baseline + extents.y_bearing + extents.height);
}

fs::path require_sans_font(const std::string& why) {
  for (const char* file : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
                           "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) return file;
  }
  throw Error("the font DejaVu Sans is not installed (needed for " + why + ")", {},
              "install it with `apt-get install fonts-dejavu-core`");
}

// ---------------------------------------------------------------------------------------------
// 256 colours

Palette::Palette(Rgb paper, const std::vector<Rgb>& inks) : nearest_(1 << 18, -1) {
  colours_.push_back(paper);
  const int steps = inks.empty() ? 0 : 255 / static_cast<int>(inks.size());
  for (const Rgb& ink : inks)
    for (int s = 1; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      auto mix = [f](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(std::lround(a + (b - a) * f)); };
      colours_.push_back({mix(paper.r, ink.r), mix(paper.g, ink.g), mix(paper.b, ink.b)});
    }
}

std::uint8_t Palette::index(Rgb c) {
  const std::size_t key = (static_cast<std::size_t>(c.r >> 2) << 12) | (static_cast<std::size_t>(c.g >> 2) << 6) | (c.b >> 2);
  std::int16_t& hit = nearest_[key];
  if (hit >= 0) return static_cast<std::uint8_t>(hit);
  long best = -1;
  std::size_t best_index = 0;
  for (std::size_t i = 0; i < colours_.size(); ++i) {
    const long dr = colours_[i].r - c.r, dg = colours_[i].g - c.g, db = colours_[i].b - c.b;
    const long d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;  // green counts most to the eye
    if (best < 0 || d < best) {
      best = d;
      best_index = i;
    }
  }
  hit = static_cast<std::int16_t>(best_index);
  return static_cast<std::uint8_t>(best_index);
}

namespace {
// Indexes pixels [from, to) of a canvas's row into `out`. Most pixels repeat the one before
// (paper, mostly): those skip the look-up.
template <class Index>
void index_run(const std::uint32_t* from, const std::uint32_t* to, std::uint8_t* out, Index index) {
  const auto colour = [](std::uint32_t p) {
    return Rgb{static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 8), static_cast<std::uint8_t>(p)};
  };
  std::uint32_t last = *from & 0xffffff;
  std::uint8_t last_index = index(colour(last));
  for (const std::uint32_t* c = from; c != to; ++c, ++out) {
    if ((*c & 0xffffff) != last) {
      last = *c & 0xffffff;
      last_index = index(colour(last));
    }
    *out = last_index;
  }
}
}  // namespace

IndexedFrame Palette::indexed(const Canvas& canvas) {
  IndexedFrame out(static_cast<std::size_t>(canvas.width()) * canvas.height());
  for (int y = 0; y < canvas.height(); ++y) {
    const std::uint32_t* row = canvas.row(y);
    index_run(row, row + canvas.width(), out.data() + static_cast<std::size_t>(y) * canvas.width(),
              [this](Rgb c) { return index(c); });
  }
  return out;
}

void Palette::index_drawn(const Canvas& canvas, IndexedFrame& frame) {
  const Canvas::Area& a = canvas.drawn();
  for (int y = a.y0; y <= a.y1; ++y) {
    const std::uint32_t* row = canvas.row(y);
    index_run(row + a.x0, row + a.x1 + 1, frame.data() + static_cast<std::size_t>(y) * canvas.width() + a.x0,
              [this](Rgb c) { return index(c); });
  }
}

}  // namespace blockrun::pictures
