// An animated GIF writer: 256-colour frames in, a GIF89a file out, with nothing but the standard
// library. Each frame after the first stores only the rectangle in which it differs from the one
// before (the rest stays on screen) and, when the palette leaves index 255 free, the unchanged
// pixels inside it as transparent; so a picture in which little moves is small and quick to
// write. The LZW coder is the variable-width one the GIF format fixes (codes of 9 to 12 bits,
// a clear code when the table is full).
#pragma once

#include <array>
#include <cstdint>
#include <fstream>
#include <filesystem>
#include <string>
#include <vector>

namespace blockrun::pictures {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// One frame: width * height palette indices, row by row.
using IndexedFrame = std::vector<std::uint8_t>;

class GifWriter {
 public:
  // Opens `file` and writes the header: the screen's size, the palette (at most 256 colours; with
  // fewer, index 255 is kept for transparency) and "loop forever". Throws Error if the file
  // cannot be written.
  GifWriter(const std::filesystem::path& file, int width, int height, const std::vector<Rgb>& palette);

  // Appends a frame shown for `delay_cs` hundredths of a second.
  void add_frame(const IndexedFrame& frame, int delay_cs);

  // Writes the trailer and closes the file; throws Error if writing failed.
  void finish();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  int width_, height_;
  int transparent_;  // the spare index, or -1
  IndexedFrame previous_;
};

// The LZW code stream of `pixels` (indices below 256) for a GIF image, in GIF's sub-blocks of at
// most 255 bytes, with the minimum code size 8 in front and the block terminator at the end.
std::string gif_lzw(const std::vector<std::uint8_t>& pixels);

}  // namespace blockrun::pictures
