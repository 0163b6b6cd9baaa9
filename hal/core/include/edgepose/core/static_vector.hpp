// SPDX-License-Identifier: Apache-2.0
/// StaticVector<T, N>: a vector with its capacity in the type; it never allocates.
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace edgepose::core {

/// Contiguous storage for up to N elements inline. Adding past capacity returns false and
/// leaves the vector unchanged (drop-and-count, as the conventions ask), never allocates.
template <typename T, std::size_t N>
class StaticVector {
 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  StaticVector() noexcept = default;
  StaticVector(const StaticVector& other) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    for (const T& v : other) push_back(v);
  }
  StaticVector& operator=(const StaticVector& other) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    if (this != &other) {
      clear();
      for (const T& v : other) push_back(v);
    }
    return *this;
  }
  ~StaticVector() { clear(); }

  static constexpr std::size_t capacity() noexcept { return N; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == N; }

  /// Appends a copy; returns false (and drops the value) when full.
  bool push_back(const T& value) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return emplace_back(value);
  }

  /// Constructs in place; returns false (and constructs nothing) when full.
  template <typename... Args>
  bool emplace_back(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args...>) {
    if (size_ == N) return false;
    ::new (static_cast<void*>(data() + size_)) T(std::forward<Args>(args)...);
    ++size_;
    return true;
  }

  void pop_back() noexcept {
    if (size_ > 0) data()[--size_].~T();
  }

  void clear() noexcept {
    while (size_ > 0) pop_back();
  }

  T& operator[](std::size_t i) noexcept { return data()[i]; }
  const T& operator[](std::size_t i) const noexcept { return data()[i]; }
  T& back() noexcept { return data()[size_ - 1]; }
  const T& back() const noexcept { return data()[size_ - 1]; }

  T* data() noexcept { return std::launder(reinterpret_cast<T*>(storage_)); }
  const T* data() const noexcept { return std::launder(reinterpret_cast<const T*>(storage_)); }
  iterator begin() noexcept { return data(); }
  iterator end() noexcept { return data() + size_; }
  const_iterator begin() const noexcept { return data(); }
  const_iterator end() const noexcept { return data() + size_; }

 private:
  alignas(T) std::byte storage_[sizeof(T) * N];
  std::size_t size_ = 0;
};

}  // namespace edgepose::core
