#include "blocks/pictures/gif.hpp"

#include <algorithm>
#include <cstring>

#include "engine/error.hpp"

namespace fs = std::filesystem;

namespace blockrun::pictures {

namespace {

constexpr int kMinCodeSize = 8;  // 256-colour pixels
constexpr int kClearCode = 1 << kMinCodeSize;
constexpr int kEndCode = kClearCode + 1;
constexpr int kMaxCodes = 4096;  // 12-bit codes

// Codes packed least significant bit first, as GIF wants them.
class BitPacker {
 public:
  void put(int code, int width) {
    bits_ |= static_cast<std::uint32_t>(code) << count_;
    count_ += width;
    while (count_ >= 8) {
      bytes_.push_back(static_cast<char>(bits_ & 0xff));
      bits_ >>= 8;
      count_ -= 8;
    }
  }
  std::string finish() {
    if (count_ > 0) bytes_.push_back(static_cast<char>(bits_ & 0xff));
    return std::move(bytes_);
  }

 private:
  std::uint32_t bits_ = 0;
  int count_ = 0;
  std::string bytes_;
};

// The LZW string table: (prefix code, next pixel) -> code, over all 2^20 keys so a look-up is one
// read. A clear code empties only the entries it filled (at most 4096), and one table serves
// every image a thread encodes.
class LzwTable {
 public:
  LzwTable() : entries_(std::size_t{1} << 20, 0) { filled_.reserve(kMaxCodes); }
  int find(int prefix, int pixel) const { return entries_[key(prefix, pixel)] - 1; }
  void add(int prefix, int pixel, int code) {
    const std::size_t k = key(prefix, pixel);
    entries_[k] = static_cast<std::uint16_t>(code + 1);
    filled_.push_back(static_cast<std::uint32_t>(k));
  }
  void clear() {
    for (const std::uint32_t k : filled_) entries_[k] = 0;
    filled_.clear();
  }

 private:
  static std::size_t key(int prefix, int pixel) { return (static_cast<std::size_t>(prefix) << 8) | static_cast<std::size_t>(pixel); }
  std::vector<std::uint16_t> entries_;  // code + 1, 0 for none
  std::vector<std::uint32_t> filled_;
};

std::string sub_blocks(const std::string& data) {
  std::string out;
  out.reserve(data.size() + data.size() / 255 + 3);
  out += static_cast<char>(kMinCodeSize);
  for (std::size_t at = 0; at < data.size(); at += 255) {
    const std::size_t n = std::min<std::size_t>(255, data.size() - at);
    out += static_cast<char>(n);
    out.append(data, at, n);
  }
  out += '\0';
  return out;
}

void put16(std::string& s, int v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>((v >> 8) & 0xff);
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

std::string gif_lzw(const std::vector<std::uint8_t>& pixels) {
  BitPacker packer;
  thread_local LzwTable table;
  table.clear();
  int width = kMinCodeSize + 1;
  int next = kEndCode + 1;
  packer.put(kClearCode, width);
  if (pixels.empty()) {
    packer.put(kEndCode, width);
    return sub_blocks(packer.finish());
  }
  int prefix = pixels[0];
  for (std::size_t i = 1; i < pixels.size(); ++i) {
    const int pixel = pixels[i];
    const int found = table.find(prefix, pixel);
    if (found >= 0) {
      prefix = found;
      continue;
    }
    packer.put(prefix, width);
    if (next < kMaxCodes) {
      if (next == (1 << width)) ++width;
      table.add(prefix, pixel, next++);
    } else {
      packer.put(kClearCode, width);
      table.clear();
      width = kMinCodeSize + 1;
      next = kEndCode + 1;
    }
    prefix = pixel;
  }
  packer.put(prefix, width);
  packer.put(kEndCode, width);
  return sub_blocks(packer.finish());
}

GifWriter::GifWriter(const fs::path& file, int width, int height, const std::vector<Rgb>& palette)
    : file_(file),
      out_(file, std::ios::binary),
      width_(width),
      height_(height),
      transparent_(palette.size() < 256 ? 255 : -1) {
  if (!out_) throw Error("cannot write " + file.string());
  std::string head = "GIF89a";
  put16(head, width);
  put16(head, height);
  head += static_cast<char>(0xf7);  // a global colour table of 256 entries, 8 bits per primary
  head += '\0';                     // background colour
  head += '\0';                     // square pixels
  for (int i = 0; i < 256; ++i) {
    const Rgb c = i < static_cast<int>(palette.size()) ? palette[i] : Rgb{};
    head += static_cast<char>(c.r);
    head += static_cast<char>(c.g);
    head += static_cast<char>(c.b);
  }
  head += "\x21\xff\x0bNETSCAPE2.0\x03\x01";  // loop forever
  put16(head, 0);
  head += '\0';
  out_.write(head.data(), static_cast<std::streamsize>(head.size()));
}

void GifWriter::add_frame(const IndexedFrame& frame, int delay_cs) {
  const auto [x, y, w, h] = changed_rectangle(frame, previous_, width_, height_);
  // Inside the rectangle, a pixel as it was is written as the spare index, "transparent": the
  // one before shows through, and long runs of it cost LZW next to nothing.
  const bool see_through = transparent_ >= 0 && !previous_.empty();
  std::string block = "\x21\xf9\x04";
  block += static_cast<char>(see_through ? 0x05 : 0x04);  // leave the frame in place; transparency
  put16(block, delay_cs);
  block += static_cast<char>(see_through ? transparent_ : 0);
  block += '\0';
  block += '\x2c';
  put16(block, x);
  put16(block, y);
  put16(block, w);
  put16(block, h);
  block += '\0';  // no local colour table, not interlaced
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * h);
  for (int row = 0; row < h; ++row) {
    const std::size_t from = static_cast<std::size_t>(y + row) * width_ + x;
    std::uint8_t* to = pixels.data() + static_cast<std::size_t>(row) * w;
    for (int k = 0; k < w; ++k)
      to[k] = see_through && frame[from + k] == previous_[from + k] ? static_cast<std::uint8_t>(transparent_) : frame[from + k];
  }
  block += gif_lzw(pixels);
  out_.write(block.data(), static_cast<std::streamsize>(block.size()));
  previous_ = frame;
}

void GifWriter::finish() {
  out_.put('\x3b');
  out_.close();
  if (!out_) throw Error("cannot write " + file_.string());
}

}  // namespace blockrun::pictures
