// A vector that keeps its first N elements in place and allocates only beyond them: for the short
// lists every compiled block has (where each input comes from, the size of each output), one or
// two long for most blocks, so that a diagram of many blocks is not as many small allocations
// more. For plain values only (trivially destructible, default-constructible: pairs of indices,
// sizes).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <type_traits>
#include <utility>

namespace blockrun {

template <class T, std::size_t N>
class SmallVector {
  static_assert(N > 0, "a SmallVector keeps at least one element in place");
  static_assert(std::is_trivially_destructible_v<T> && std::is_default_constructible_v<T>,
                "SmallVector holds plain values");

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
      release();
      take(other);
    }
    return *this;
  }
  SmallVector& operator=(std::initializer_list<T> values) {
    assign(values.begin(), values.end());
    return *this;
  }
  ~SmallVector() { release(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return capacity_; }
  bool is_in_place() const { return data_ == in_place_; }  // no allocation made

  T* data() { return data_; }
  const T* data() const { return data_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

  void clear() { size_ = 0; }
  void reserve(std::size_t count) {
    if (count > capacity_) grow(count);
  }
  void assign(std::size_t count, const T& value) {
    clear();
    reserve(count);
    std::fill(data_, data_ + count, value);
    size_ = static_cast<std::uint32_t>(count);
  }
  template <class Iterator>
  void assign(Iterator first, Iterator last) {
    clear();
    reserve(static_cast<std::size_t>(std::distance(first, last)));
    size_ = static_cast<std::uint32_t>(std::copy(first, last, data_) - data_);
  }
  void push_back(const T& value) { emplace_back(value); }
  template <class... Args>
  T& emplace_back(Args&&... args) {
    if (size_ == capacity_) grow(2 * capacity_);
    data_[size_] = T(std::forward<Args>(args)...);
    return data_[size_++];
  }

  friend bool operator==(const SmallVector& a, const SmallVector& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  void grow(std::size_t count) {
    T* const heap = new T[count];
    std::copy(begin(), end(), heap);
    release();
    data_ = heap;
    capacity_ = static_cast<std::uint32_t>(count);
  }
  // Back to the place inside (the size is the caller's to set).
  void release() {
    if (data_ != in_place_) delete[] data_;
    data_ = in_place_;
    capacity_ = N;
  }
  // Takes `other`'s elements, leaving it empty: its allocation, or a copy of those in its place.
  void take(SmallVector& other) {
    if (other.data_ == other.in_place_) {
      std::copy(other.begin(), other.end(), in_place_);
    } else {
      data_ = other.data_;
      capacity_ = other.capacity_;
      other.data_ = other.in_place_;
      other.capacity_ = N;
    }
    size_ = other.size_;
    other.size_ = 0;
  }

  T in_place_[N]{};
  T* data_ = in_place_;
  std::uint32_t size_ = 0;
  std::uint32_t capacity_ = N;
};

}  // namespace blockrun
