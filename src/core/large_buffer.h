/// @file large_buffer.h
/// @brief An uninitialised array for the stages' big dense blocks (a part's voxels, a
/// part's dense copy). From 2 MiB on it is mapped on its own and advised to use
/// transparent huge pages: on the virtual machines charmix runs on every 4 KiB page first
/// touched costs a fault of ~10 us (2.6 ms per MB written), a 2 MiB page one fault for
/// all of it (0.1-1.6 ms per MB here, by how recently the memory was in use).
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

namespace charmix {

namespace detail {
/// `bytes` of uninitialised memory, aligned for any type. @throws std::bad_alloc
void* allocateLarge(size_t bytes);
void freeLarge(void* p, size_t bytes) noexcept;
}  // namespace detail

template <class T>
class LargeBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  LargeBuffer() = default;
  explicit LargeBuffer(size_t n)
      : data_(static_cast<T*>(detail::allocateLarge(n * sizeof(T)))), size_(n) {}
  ~LargeBuffer() { detail::freeLarge(data_, size_ * sizeof(T)); }
  LargeBuffer(LargeBuffer&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  LargeBuffer& operator=(LargeBuffer&& o) noexcept {
    if (this != &o) {
      detail::freeLarge(data_, size_ * sizeof(T));
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
    }
    return *this;
  }
  LargeBuffer(const LargeBuffer&) = delete;
  LargeBuffer& operator=(const LargeBuffer&) = delete;

  T* get() const { return data_; }
  size_t size() const { return size_; }
  T& operator[](size_t i) const { return data_[i]; }
  explicit operator bool() const { return data_ != nullptr; }

 private:
  T* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace charmix
