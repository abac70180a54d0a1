// A small RGB canvas for the pictures blockrun draws itself (the arm's animation), drawn with
// cairo (package libcairo2-dev): antialiased thick lines, discs, rings and squares, and text
// through FreeType (libfreetype-dev) in Debian's DejaVu Sans (fonts-dejavu-core); and the
// reduction to a 256-colour palette a GIF needs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "blocks/pictures/gif.hpp"

namespace blockrun::pictures {

Rgb rgb(std::uint32_t hex);  // 0xRRGGBB

class Canvas {
 public:
  // Throws Error naming the package to install when cairo cannot be loaded.
  Canvas(int width, int height, Rgb paper);
  Canvas(const Canvas& other);
  Canvas& operator=(const Canvas& other);
  ~Canvas();
  int width() const { return width_; }
  int height() const { return height_; }
  // Row y, `width()` pixels of 0x??RRGGBB (cairo's RGB24: in memory B, G, R and a spare byte).
  const std::uint32_t* row(int y) const;

  // Pixel coordinates: x to the right, y down, (0.5, 0.5) the centre of the top-left pixel.
  // Lines have round ends.
  void line(Eigen::Vector2d a, Eigen::Vector2d b, double thickness, Rgb ink);
  void polyline(const std::vector<Eigen::Vector2d>& points, double thickness, Rgb ink);
  // Dashes of `dash` pixels with gaps of `gap` pixels, measured along the whole polyline.
  void dashed_polyline(const std::vector<Eigen::Vector2d>& points, double thickness, double dash, double gap, Rgb ink);
  void disc(Eigen::Vector2d centre, double radius, Rgb ink);
  void ring(Eigen::Vector2d centre, double radius, double thickness, Rgb ink);
  void square(Eigen::Vector2d centre, double half_side, Rgb ink);

  // The pixels drawn on since the last forget_drawn(), as a rectangle (empty: x1 < x0).
  struct Area {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  };
  const Area& drawn() const { return drawn_; }
  void forget_drawn() { drawn_ = Area{width_, height_, -1, -1}; }
  // Copies `area` from `other` (a canvas of the same size); not counted as drawn.
  void restore(const Canvas& other, Area area);

 private:
  friend class Font;
  struct Cairo;  // the image surface and its drawing context
  void stroke_path(double thickness, Rgb ink);
  void fill_path(Rgb ink);
  // Counts the box [x0, x1] x [y0, y1] (in pixel coordinates) as drawn on.
  void mark_drawn(double x0, double y0, double x1, double y1);

  int width_, height_;
  std::unique_ptr<Cairo> cairo_;
  Area drawn_;
};

// Text in one face and size.
class Font {
 public:
  // Throws Error naming the package to install when `file` cannot be read.
  Font(const std::filesystem::path& file, int pixel_size);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  enum class Align { Left, Centre, Right };
  // Draws UTF-8 `text` with its baseline at y, starting at, centred on or ending at x.
  void draw(Canvas& canvas, double x, double y, const std::string& text, Rgb ink, Align align = Align::Left);
  int text_width(const std::string& text);
  int ascent() const { return ascent_; }

 private:
  struct Face;  // FreeType's face and cairo's font made of it
  std::unique_ptr<Face> face_;
  int ascent_ = 0;
};

// DejaVu Sans, where Debian's fonts-dejavu-core puts it; throws Error naming the package (and
// `why`) when it is not installed.
std::filesystem::path require_sans_font(const std::string& why);

// A palette of ramps from the paper to each ink (as many steps as 256 colours allow) and the
// nearest of its colours for any pixel: the antialiased edges of a picture drawn in a few inks
// keep their shades in a GIF.
class Palette {
 public:
  Palette(Rgb paper, const std::vector<Rgb>& inks);
  const std::vector<Rgb>& colours() const { return colours_; }
  std::uint8_t index(Rgb c);
  IndexedFrame indexed(const Canvas& canvas);
  // Indexes only the canvas's drawn() area into `frame` (an indexed copy of it otherwise).
  void index_drawn(const Canvas& canvas, IndexedFrame& frame);

 private:
  std::vector<Rgb> colours_;
  std::vector<std::int16_t> nearest_;  // by 5-bit r, g, b; -1 not looked up yet
};

}  // namespace blockrun::pictures
