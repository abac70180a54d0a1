// Names to positions in a list whose elements carry those names (a diagram's blocks): an
// open-addressing table of (hash, position) slots. A lookup reads one 8-byte slot, and the named
// element only when the hashes agree; a node-based map read two or three scattered nodes per
// lookup, which was most of linking 100,000 blocks.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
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

  // The position of `name`, or none; name_of(position) gives a position's name.
  template <class NameOf>
  std::optional<std::size_t> find(std::string_view name, const NameOf& name_of) const {
    if (slots_.empty()) return std::nullopt;
    const std::uint32_t h = hash(name);
    for (std::size_t i = h & mask(); slots_[i].position != 0; i = (i + 1) & mask())
      if (slots_[i].hash == h && name_of(slots_[i].position - 1) == name) return slots_[i].position - 1;
    return std::nullopt;
  }

  // Adds a name that is not in the index yet.
  void insert(std::string_view name, std::size_t position) {
    if (2 * (size_ + 1) > slots_.size()) rehash(capacity_for(size_ + 1));
    place({hash(name), static_cast<std::uint32_t>(position + 1)});
    ++size_;
  }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    std::uint32_t position = 0;  // position + 1; 0: empty
  };
  static std::uint32_t hash(std::string_view name) {
    const std::size_t h = std::hash<std::string_view>{}(name);
    return static_cast<std::uint32_t>(h ^ (h >> 32));
  }
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  std::size_t mask() const { return slots_.size() - 1; }
  void place(Slot s) {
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
  std::size_t size_ = 0;
};

}  // namespace blockrun
