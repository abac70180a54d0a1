#include "blocks/pictures/gif.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "engine/error.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

namespace {

// giflib writes through this, into the std::ofstream its user data points to: the file gets the
// permissions any other file blockrun writes gets (giflib's own open makes it private).
// The errno of this thread's last failed write (giflib only says that it failed).
thread_local int write_errno = 0;

int write_bytes(GifFileType* gif, const GifByteType* bytes, int count) {
  auto& out = *static_cast<std::ofstream*>(gif->UserData);
  if (!out) return 0;
  errno = 0;
  out.write(reinterpret_cast<const char*>(bytes), count);
  if (!out) write_errno = errno;
  return out ? count : 0;
}

// The smallest rectangle holding every pixel where `frame` differs from `before`
// (x, y, width, height); the whole frame when there is no `before`; one pixel when nothing changed.
std::array<int, 4> changed_rectangle(const IndexedFrame& frame, const IndexedFrame& before, int width, int height) {
  if (before.size() != frame.size()) return {0, 0, width, height};
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* a = frame.data() + static_cast<std::size_t>(y) * width;
    const std::uint8_t* b = before.data() + static_cast<std::size_t>(y) * width;
    if (std::memcmp(a, b, static_cast<std::size_t>(width)) == 0) continue;  // most rows
    int first = 0;
    while (first < width && a[first] == b[first]) ++first;
    if (first == width) continue;
    int last = width - 1;
    while (a[last] == b[last]) --last;
    x0 = std::min(x0, first);
    x1 = std::max(x1, last);
    y0 = std::min(y0, y);
    y1 = y;
  }
  if (x1 < 0) return {0, 0, 1, 1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

void GifWriter::Close::operator()(GifFileType* gif) const {
  auto* out = static_cast<std::ofstream*>(gif->UserData);
  EGifCloseFile(gif, nullptr);
  delete out;
}

void GifWriter::check(int status) const {
  if (status == GIF_OK) return;
  if (gif_->Error == E_GIF_ERR_WRITE_FAILED) throw write_failure(file_.string(), "the animation", write_errno);
  throw Error("cannot write " + file_.string() + ": " + GifErrorString(gif_->Error));
}

GifWriter::GifWriter(const fs::path& file, int width, int height, const std::vector<Rgb>& palette)
    : file_(file), width_(width), height_(height), transparent_(palette.size() < 256 ? 255 : -1) {
  write_errno = 0;
  errno = 0;
  auto out = std::make_unique<std::ofstream>(file, std::ios::binary);
  if (!*out) throw write_failure(file.string(), "the animation", errno);
  int error = 0;
  GifFileType* gif = EGifOpen(out.get(), write_bytes, &error);
  if (!gif) throw Error("cannot write " + file.string() + ": " + GifErrorString(error));
  out.release();
  gif_.reset(gif);
  EGifSetGifVersion(gif, true);  // GIF89a: delays, transparency, looping
  std::array<GifColorType, 256> colours{};
  for (std::size_t i = 0; i < std::min<std::size_t>(palette.size(), colours.size()); ++i)
    colours[i] = {palette[i].r, palette[i].g, palette[i].b};
  const std::unique_ptr<ColorMapObject, void (*)(ColorMapObject*)> map(GifMakeMapObject(256, colours.data()),
                                                                        GifFreeMapObject);
  check(EGifPutScreenDesc(gif, width, height, 8, 0, map.get()));
  const GifByteType loop[3] = {1, 0, 0};  // NETSCAPE2.0's sub-block 1: loop forever
  check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE));
  check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"));
  check(EGifPutExtensionBlock(gif, 3, loop));
  check(EGifPutExtensionTrailer(gif));
}

void GifWriter::add_frame(const IndexedFrame& frame, int delay_cs) {
  const auto [x, y, w, h] = changed_rectangle(frame, previous_, width_, height_);
  // Inside the rectangle, a pixel as it was is written as the spare index, "transparent": the
  // one before shows through, and long runs of it cost LZW next to nothing.
  const bool see_through = transparent_ >= 0 && !previous_.empty();
  GraphicsControlBlock control{};
  control.DisposalMode = DISPOSE_DO_NOT;  // leave the frame in place
  control.DelayTime = delay_cs;
  control.TransparentColor = see_through ? transparent_ : NO_TRANSPARENT_COLOR;
  GifByteType extension[4];
  EGifGCBToExtension(&control, extension);
  check(EGifPutExtension(gif_.get(), GRAPHICS_EXT_FUNC_CODE, 4, extension));
  check(EGifPutImageDesc(gif_.get(), x, y, w, h, false, nullptr));
  std::vector<GifPixelType> line(static_cast<std::size_t>(w));
  for (int row = 0; row < h; ++row) {
    const std::size_t from = static_cast<std::size_t>(y + row) * width_ + x;
    for (int k = 0; k < w; ++k)
      line[k] = see_through && frame[from + k] == previous_[from + k] ? static_cast<GifPixelType>(transparent_) : frame[from + k];
    check(EGifPutLine(gif_.get(), line.data(), w));
  }
  previous_ = frame;
}

void GifWriter::finish() {
  GifFileType* gif = gif_.release();
  std::unique_ptr<std::ofstream> out(static_cast<std::ofstream*>(gif->UserData));
  int error = 0;
  const bool closed = EGifCloseFile(gif, &error) == GIF_OK;  // writes the trailer, frees `gif`
  const bool wrote = static_cast<bool>(*out);
  errno = 0;
  out->close();  // the last of the stream's buffer: a full disk often shows here
  if (!wrote || !*out || (!closed && error == E_GIF_ERR_WRITE_FAILED))
    throw write_failure(file_.string(), "the animation", write_errno != 0 ? write_errno : errno);
  if (!closed) throw Error("cannot write " + file_.string() + ": " + GifErrorString(error));
}

}  // namespace blockrun::pictures
