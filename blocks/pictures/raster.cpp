#include "blocks/pictures/raster.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

#include "engine/error.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

Rgb rgb(std::uint32_t hex) {
  return {static_cast<std::uint8_t>(hex >> 16), static_cast<std::uint8_t>(hex >> 8), static_cast<std::uint8_t>(hex)};
}

// ---------------------------------------------------------------------------------------------
// Shapes

Canvas::Canvas(int width, int height, Rgb paper)
    : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height, paper) {
  forget_drawn();
}

void Canvas::blend(int x, int y, double coverage, Rgb ink) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || coverage <= 0) return;
  drawn_.x0 = std::min(drawn_.x0, x);
  drawn_.y0 = std::min(drawn_.y0, y);
  drawn_.x1 = std::max(drawn_.x1, x);
  drawn_.y1 = std::max(drawn_.y1, y);
  Rgb& p = pixels_[static_cast<std::size_t>(y) * width_ + x];
  if (coverage >= 1) {
    p = ink;
    return;
  }
  auto mix = [coverage](std::uint8_t under, std::uint8_t over) {
    return static_cast<std::uint8_t>(std::lround(under + (over - under) * coverage));
  };
  p = {mix(p.r, ink.r), mix(p.g, ink.g), mix(p.b, ink.b)};
}

void Canvas::restore(const Canvas& other, Area area) {
  for (int y = area.y0; y <= area.y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    std::copy(other.pixels_.begin() + row + area.x0, other.pixels_.begin() + row + area.x1 + 1, pixels_.begin() + row + area.x0);
  }
}

namespace {

// Calls paint(x, y, d) for each pixel within `reach` of the box [lo, hi], d being what
// distance(centre of the pixel) returns.
template <class Distance, class Paint>
void for_pixels_near(const Canvas& canvas, Eigen::Vector2d lo, Eigen::Vector2d hi, double reach, Distance distance,
                     Paint paint) {
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x() - reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y() - reach)));
  const int x1 = std::min(canvas.width() - 1, static_cast<int>(std::ceil(hi.x() + reach)));
  const int y1 = std::min(canvas.height() - 1, static_cast<int>(std::ceil(hi.y() + reach)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) paint(x, y, distance(Eigen::Vector2d(x + 0.5, y + 0.5)));
}

// The part of a pixel covered by a shape whose edge is `inside` pixels away (negative: outside).
double coverage_at(double inside) { return std::clamp(inside + 0.5, 0.0, 1.0); }

}  // namespace

void Canvas::line(Eigen::Vector2d a, Eigen::Vector2d b, double thickness, Rgb ink) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double half = thickness / 2;
  auto distance = [&](const Eigen::Vector2d& p) {
    const double s = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    return (p - (a + s * ab)).norm();
  };
  for_pixels_near(*this, a.cwiseMin(b), a.cwiseMax(b), half + 1, distance,
                  [&](int x, int y, double d) { blend(x, y, coverage_at(half - d), ink); });
}

void Canvas::polyline(const std::vector<Eigen::Vector2d>& points, double thickness, Rgb ink) {
  for (std::size_t i = 1; i < points.size(); ++i) line(points[i - 1], points[i], thickness, ink);
}

void Canvas::dashed_polyline(const std::vector<Eigen::Vector2d>& points, double thickness, double dash, double gap,
                             Rgb ink) {
  const double period = dash + gap;
  double along = 0;  // length drawn so far, from the first point
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d a = points[i - 1], ab = points[i] - a;
    const double length = ab.norm();
    double s = 0;
    while (s < length) {
      const double phase = std::fmod(along + s, period);
      const double step = std::min(length - s, phase < dash ? dash - phase : period - phase);
      if (phase < dash) line(a + ab * (s / length), a + ab * ((s + step) / length), thickness, ink);
      s += step;
    }
    along += length;
  }
}

void Canvas::disc(Eigen::Vector2d centre, double radius, Rgb ink) {
  for_pixels_near(*this, centre, centre, radius + 1, [&](const Eigen::Vector2d& p) { return (p - centre).norm(); },
                  [&](int x, int y, double d) { blend(x, y, coverage_at(radius - d), ink); });
}

void Canvas::ring(Eigen::Vector2d centre, double radius, double thickness, Rgb ink) {
  for_pixels_near(*this, centre, centre, radius + thickness + 1,
                  [&](const Eigen::Vector2d& p) { return std::abs((p - centre).norm() - radius); },
                  [&](int x, int y, double d) { blend(x, y, coverage_at(thickness / 2 - d), ink); });
}

void Canvas::square(Eigen::Vector2d centre, double half_side, Rgb ink) {
  for_pixels_near(*this, centre, centre, half_side + 1,
                  [&](const Eigen::Vector2d& p) { return (p - centre).cwiseAbs().maxCoeff(); },
                  [&](int x, int y, double d) { blend(x, y, coverage_at(half_side - d), ink); });
}

// ---------------------------------------------------------------------------------------------
// Text

struct Font::Library {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Library() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

Font::Font(const fs::path& file, int pixel_size) : library_(std::make_unique<Library>()) {
  if (FT_Init_FreeType(&library_->library) != 0) throw Error("cannot start FreeType");
  if (FT_New_Face(library_->library, file.c_str(), 0, &library_->face) != 0)
    throw Error("cannot read the font " + file.string(), {}, "install it with `apt-get install fonts-dejavu-core`");
  FT_Set_Pixel_Sizes(library_->face, 0, static_cast<FT_UInt>(pixel_size));
  ascent_ = static_cast<int>(library_->face->size->metrics.ascender >> 6);
}

Font::~Font() = default;

const Font::Glyph& Font::glyph(char32_t c) {
  auto it = glyphs_.find(c);
  if (it != glyphs_.end()) return it->second;
  Glyph g;
  FT_Face face = library_->face;
  if (FT_Load_Char(face, c, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
    const FT_Bitmap& bitmap = face->glyph->bitmap;
    g.left = face->glyph->bitmap_left;
    g.top = face->glyph->bitmap_top;
    g.width = static_cast<int>(bitmap.width);
    g.rows = static_cast<int>(bitmap.rows);
    g.advance = static_cast<int>(face->glyph->advance.x >> 6);
    g.coverage.resize(static_cast<std::size_t>(g.width) * g.rows);
    for (int r = 0; r < g.rows; ++r)
      std::copy_n(bitmap.buffer + r * bitmap.pitch, g.width, g.coverage.data() + static_cast<std::size_t>(r) * g.width);
  }
  return glyphs_.emplace(c, std::move(g)).first->second;
}

namespace {
std::u32string code_points(const std::string& utf8) {
  std::u32string out;
  for (std::size_t i = 0; i < utf8.size();) {
    const auto byte = static_cast<unsigned char>(utf8[i]);
    const int extra = byte >= 0xf0 ? 3 : byte >= 0xe0 ? 2 : byte >= 0xc0 ? 1 : 0;
    char32_t c = extra == 0 ? byte : byte & (0x3f >> extra);
    for (int k = 1; k <= extra && i + k < utf8.size(); ++k) c = (c << 6) | (static_cast<unsigned char>(utf8[i + k]) & 0x3f);
    out += c;
    i += 1 + extra;
  }
  return out;
}
}  // namespace

int Font::text_width(const std::string& text) {
  int width = 0;
  for (char32_t c : code_points(text)) width += glyph(c).advance;
  return width;
}

void Font::draw(Canvas& canvas, double x, double y, const std::string& text, Rgb ink, Align align) {
  int pen = static_cast<int>(std::lround(x));
  if (align == Align::Centre) pen -= text_width(text) / 2;
  if (align == Align::Right) pen -= text_width(text);
  const int baseline = static_cast<int>(std::lround(y));
  for (char32_t c : code_points(text)) {
    const Glyph& g = glyph(c);
    for (int r = 0; r < g.rows; ++r)
      for (int k = 0; k < g.width; ++k)
        canvas.blend(pen + g.left + k, baseline - g.top + r, g.coverage[static_cast<std::size_t>(r) * g.width + k] / 255.0, ink);
    pen += g.advance;
  }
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
// Indexes pixels [from, to) of `pixels` into `out`. Most pixels repeat the one before (paper,
// mostly): those skip the look-up.
template <class Index>
void index_run(const Rgb* from, const Rgb* to, std::uint8_t* out, Index index) {
  Rgb last = *from;
  std::uint8_t last_index = index(last);
  for (const Rgb* c = from; c != to; ++c, ++out) {
    if (c->r != last.r || c->g != last.g || c->b != last.b) {
      last = *c;
      last_index = index(last);
    }
    *out = last_index;
  }
}
}  // namespace

IndexedFrame Palette::indexed(const Canvas& canvas) {
  IndexedFrame out(canvas.pixels().size());
  if (!out.empty())
    index_run(canvas.pixels().data(), canvas.pixels().data() + out.size(), out.data(), [this](Rgb c) { return index(c); });
  return out;
}

void Palette::index_drawn(const Canvas& canvas, IndexedFrame& frame) {
  const Canvas::Area& a = canvas.drawn();
  for (int y = a.y0; y <= a.y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * canvas.width();
    index_run(canvas.pixels().data() + row + a.x0, canvas.pixels().data() + row + a.x1 + 1, frame.data() + row + a.x0,
              [this](Rgb c) { return index(c); });
  }
}

}  // namespace blockrun::pictures
