// A vector that keeps its first N elements in place and allocates only beyond them: for the short
// lists every block and compiled block has (its ports, where each input comes from, the size of
// each output), one or two long for most blocks, so that a diagram of many blocks is not as many
// small allocations more, and a block's ports sit in the block itself. Indexing goes through one
// pointer, as a std::vector's does, wherever the elements are.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <new>
#include <utility>

namespace blockrun {

template <class T, std::size_t N>
class SmallVector {
  static_assert(N > 0, "a SmallVector keeps at least one element in place");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  SmallVector() = default;
  SmallVector(std::initializer_list<T> values) { assign(values.begin(), values.end()); }
  SmallVector(const SmallVector& other) { assign(other.begin(), other.end()); }
  SmallVector(SmallVector&& other) noexcept { take(other); }
  SmallVector& operator=(const SmallVector& other) {
    if (this != &other) assign(other.begin(), other.end());
    return *this;
  }
  SmallVector& operator=(SmallVector&& other) noexcept {
    if (this != &other) {
      clear();
      release();
      take(other);
    }
    return *this;
  }
  SmallVector& operator=(std::initializer_list<T> values) {
    assign(values.begin(), values.end());
    return *this;
  }
  ~SmallVector() {
    clear();
    release();
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return capacity_; }
  bool is_in_place() const { return data_ == in_place(); }  // no allocation made

  T* data() { return data_; }
  const T* data() const { return data_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

  void clear() {
    std::destroy(begin(), end());
    size_ = 0;
  }
  void reserve(std::size_t count) {
    if (count > capacity_) grow(count);
  }
  void assign(std::size_t count, const T& value) {
    clear();
    reserve(count);
    std::uninitialized_fill_n(data_, count, value);
    size_ = static_cast<std::uint32_t>(count);
  }
  template <class Iterator>
  void assign(Iterator first, Iterator last) {
    clear();
    const auto count = static_cast<std::size_t>(std::distance(first, last));
    reserve(count);
    std::uninitialized_copy(first, last, data_);
    size_ = static_cast<std::uint32_t>(count);
  }
  void push_back(const T& value) { emplace_back(value); }
  void push_back(T&& value) { emplace_back(std::move(value)); }
  template <class... Args>
  T& emplace_back(Args&&... args) {
    if (size_ == capacity_) {
      T value(std::forward<Args>(args)...);  // before growing: the arguments may be elements
      grow(2 * capacity_);
      return *::new (static_cast<void*>(data_ + size_++)) T(std::move(value));
    }
    return *::new (static_cast<void*>(data_ + size_++)) T(std::forward<Args>(args)...);
  }

  friend bool operator==(const SmallVector& a, const SmallVector& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  T* in_place() { return reinterpret_cast<T*>(in_place_); }
  const T* in_place() const { return reinterpret_cast<const T*>(in_place_); }
  void grow(std::size_t count) {
    T* const heap = std::allocator<T>().allocate(count);
    std::uninitialized_move(begin(), end(), heap);
    std::destroy(begin(), end());
    release();
    data_ = heap;
    capacity_ = static_cast<std::uint32_t>(count);
  }
  // Gives back the heap's room, if any, and points at the place inside (no elements are left).
  void release() {
    if (data_ != in_place()) std::allocator<T>().deallocate(data_, capacity_);
    data_ = in_place();
    capacity_ = N;
  }
  // Takes `other`'s elements, leaving it empty: its allocation, or its elements moved from its
  // place into this one's (this one holds none).
  void take(SmallVector& other) {
    if (other.is_in_place()) {
      std::uninitialized_move(other.begin(), other.end(), in_place());
      size_ = other.size_;
      other.clear();
    } else {
      data_ = other.data_;
      capacity_ = other.capacity_;
      size_ = other.size_;
      other.data_ = other.in_place();
      other.capacity_ = N;
      other.size_ = 0;
    }
  }

  alignas(T) std::byte in_place_[N * sizeof(T)];
  T* data_ = in_place();
  std::uint32_t size_ = 0;
  std::uint32_t capacity_ = N;
};

}  // namespace blockrun
