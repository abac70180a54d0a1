// An animated GIF writer: 256-colour frames in, a GIF89a file out, encoded by giflib (package
// libgif-dev). Each frame after the first stores only the rectangle in which it differs from the
// one before (the rest stays on screen) and, when the palette leaves index 255 free, the
// unchanged pixels inside it as transparent; so a picture in which little moves is small and
// quick to write.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

struct GifFileType;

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
  struct Close {
    void operator()(GifFileType* gif) const;
  };
  // Throws Error naming the file and giflib's reason when `status` is not GIF_OK.
  void check(int status) const;

  std::filesystem::path file_;
  std::unique_ptr<GifFileType, Close> gif_;
  int width_, height_;
  int transparent_;  // the spare index, or -1
  IndexedFrame previous_;
};

}  // namespace blockrun::pictures
