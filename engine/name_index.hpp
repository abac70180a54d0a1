// Names to positions (a diagram's blocks by name, the registry's block types): an open-addressing
// table whose slots hold each name's hash, position and place in one text of all the names. A
// lookup reads a slot and, when the hashes agree, that name in the text, which stays small enough
// to be in cache: a node-based map read two or three scattered nodes per lookup, and reading the
// block itself to compare its name missed the cache once more; together they were most of
// linking 100,000 blocks.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace blockrun {

class NameIndex {
 public:
  std::size_t size() const { return size_; }

  // Room for n names without growing.
  void reserve(std::size_t n) {
    if (2 * n > slots_.size()) rehash(capacity_for(n));
  }

  // The position given with `name`, or none.
  std::optional<std::size_t> find(std::string_view name) const {
    if (slots_.empty()) return std::nullopt;
    const Slot& s = slots_[slot_of(name, hash(name))];
    return s.position != 0 ? std::optional<std::size_t>(s.position - 1) : std::nullopt;
  }

  // Adds a name with its position, unless the name is there already: then its position, and the
  // index is as it was (one search for both).
  std::optional<std::size_t> insert_new(std::string_view name, std::size_t position) {
    if (2 * (size_ + 1) > slots_.size()) rehash(capacity_for(size_ + 1));
    const std::uint32_t h = hash(name);
    Slot& s = slots_[slot_of(name, h)];
    if (s.position != 0) return s.position - 1;
    s = {h, static_cast<std::uint32_t>(position + 1), static_cast<std::uint32_t>(text_.size()),
         static_cast<std::uint32_t>(name.size())};
    text_.append(name);
    ++size_;
    return std::nullopt;
  }

  // Adds a name that is not in the index yet.
  void insert(std::string_view name, std::size_t position) { insert_new(name, position); }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    std::uint32_t position = 0;  // position + 1; 0: empty
    std::uint32_t offset = 0;    // the name in text_
    std::uint32_t length = 0;
  };
  // Eight bytes at a time, each word mixed in by a multiplication and a shift, the length
  // first, inline: a short name (most) costs a word or two, where std::hash's call into
  // libstdc++ was 40% of a lookup. No defence against names chosen to collide: a diagram's
  // author would only slow the loading of their own diagram.
  static std::uint32_t hash(std::string_view name) {
    constexpr std::uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;
    std::uint64_t h = name.size() * kMultiplier;
    const auto mix = [&h](std::uint64_t word) {
      h = (h ^ word) * kMultiplier;
      h ^= h >> 29;
    };
    const char* p = name.data();
    std::size_t left = name.size();
    for (; left >= 8; p += 8, left -= 8) {
      std::uint64_t word;
      std::memcpy(&word, p, 8);
      mix(word);
    }
    // The last 1 to 7 bytes in one word: two 4-byte reads that may overlap, or 1 to 3 bytes
    // (the length, mixed in first, tells apart what an overlap could make alike).
    if (left >= 4) {
      std::uint32_t first, last;
      std::memcpy(&first, p, 4);
      std::memcpy(&last, p + left - 4, 4);
      mix(first | std::uint64_t{last} << 32);
    } else if (left > 0) {
      const auto byte = [p](std::size_t i) { return std::uint64_t{static_cast<unsigned char>(p[i])}; };
      mix(byte(0) | byte(left / 2) << 8 | byte(left - 1) << 16);
    }
    h *= kMultiplier;
    return static_cast<std::uint32_t>(h ^ (h >> 32));
  }
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  std::size_t mask() const { return slots_.size() - 1; }
  // The slot that holds `name` (hashed h), or the empty one where it would go.
  std::size_t slot_of(std::string_view name, std::uint32_t h) const {
    std::size_t i = h & mask();
    for (; slots_[i].position != 0; i = (i + 1) & mask()) {
      const Slot& s = slots_[i];
      if (s.hash == h && std::string_view(text_.data() + s.offset, s.length) == name) break;
    }
    return i;
  }
  void place(const Slot& s) {
    std::size_t i = s.hash & mask();
    while (slots_[i].position != 0) i = (i + 1) & mask();
    slots_[i] = s;
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    for (const Slot& s : old)
      if (s.position != 0) place(s);
  }

  std::vector<Slot> slots_;  // a power of two, at most half full
  std::string text_;         // every name, one after another
  std::size_t size_ = 0;
};

}  // namespace blockrun
