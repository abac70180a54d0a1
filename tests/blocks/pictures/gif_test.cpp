// The GIF writer (pictures/gif, through giflib): what ImageMagick decodes is, pixel for pixel,
// what was written, through LZW table clears and frames that store only their changed rectangle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "blocks/pictures/gif.hpp"

namespace fs = std::filesystem;
using namespace blockrun::pictures;

namespace {

// Every frame of `file` as it shows on screen (coalesced), RGB bytes, frame after frame.
std::string decoded_rgb(const fs::path& file) {
  const std::string command = "convert '" + file.string() + "' -coalesce rgb:- 2>/dev/null";
  std::string bytes;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return bytes;
  std::array<char, 65536> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) bytes.append(buffer.data(), n);
  pclose(pipe);
  return bytes;
}

void append_rgb(std::string& out, const IndexedFrame& frame, const std::vector<Rgb>& palette) {
  for (std::uint8_t i : frame) {
    out += static_cast<char>(palette[i].r);
    out += static_cast<char>(palette[i].g);
    out += static_cast<char>(palette[i].b);
  }
}

// Four frames written and decoded again with a palette of `colours` entries (below 256: the
// unchanged pixels are written as transparent).
void check_round_trip(int colours) {
  const int width = 120, height = 90;
  std::vector<Rgb> palette(colours);
  for (int i = 0; i < colours; ++i)
    palette[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), static_cast<std::uint8_t>((i * 37) % 256)};
  // Frame 1: noise, so the string table fills and is cleared several times.
  std::mt19937 random(7);
  IndexedFrame first(static_cast<std::size_t>(width) * height);
  for (auto& p : first) p = static_cast<std::uint8_t>(random() % colours);
  // Frame 2: a rectangle changed; frame 3: nothing changed; frame 4: one flat colour.
  IndexedFrame second = first;
  for (int y = 30; y < 41; ++y)
    for (int x = 50; x < 77; ++x) second[static_cast<std::size_t>(y) * width + x] = static_cast<std::uint8_t>((x + y) % colours);
  for (int x = 0; x < 60; ++x) second[static_cast<std::size_t>(35) * width + x] = first[static_cast<std::size_t>(35) * width + x];
  const IndexedFrame fourth(first.size(), 100);

  const fs::path file = fs::temp_directory_path() / ("blockrun-gif-test-" + std::to_string(::getpid()) + "-" +
                                                     std::to_string(colours) + ".gif");
  GifWriter gif(file, width, height, palette);
  std::string expected;
  for (const IndexedFrame* frame : std::vector<const IndexedFrame*>{&first, &second, &second, &fourth}) {
    gif.add_frame(*frame, 3);
    append_rgb(expected, *frame, palette);
  }
  gif.finish();
  const std::string decoded = decoded_rgb(file);
  fs::remove(file);
  ASSERT_EQ(decoded.size(), expected.size()) << colours << " colours";
  EXPECT_TRUE(decoded == expected) << colours << " colours";
}

TEST(Gif, ImageMagickDecodesExactlyTheFramesWritten) {
  if (std::system("command -v convert >/dev/null 2>&1") != 0) GTEST_SKIP() << "ImageMagick missing";
  check_round_trip(256);
  check_round_trip(200);
}

TEST(Gif, AFlatFrameIsShortAndTheFileReadableAsAnyOther) {
  const fs::path file = fs::temp_directory_path() / ("blockrun-gif-test-" + std::to_string(::getpid()) + "-flat.gif");
  const fs::path other = fs::path(file).replace_extension(".txt");
  GifWriter gif(file, 640, 540, std::vector<Rgb>(200));
  gif.add_frame(IndexedFrame(640 * 540, 0), 3);
  gif.finish();
  std::ofstream(other) << "x";
  // Runs grow one pixel per code: about 830 codes of 12 bits, after the 800 bytes of header.
  EXPECT_LT(fs::file_size(file), 800u + 3000u);
  EXPECT_EQ(fs::status(file).permissions(), fs::status(other).permissions());
  fs::remove(file);
  fs::remove(other);
}

}  // namespace
