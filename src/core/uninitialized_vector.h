/// @file uninitialized_vector.h
/// @brief A std::vector whose resize leaves trivial elements uninitialised, for large
/// buffers that are filled right after (in parallel), where zeroing first would cost a
/// serial pass over memory that is about to be overwritten.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace charmix {

/// Allocator adaptor: construct() without arguments default-initialises (no zeroing of
/// trivial types); every other construct() is the underlying allocator's.
template <class T, class Base = std::allocator<T>>
class DefaultInitAllocator : public Base {
  using Traits = std::allocator_traits<Base>;

 public:
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U, typename Traits::template rebind_alloc<U>>;
  };
  using Base::Base;

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    Traits::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
  }
};

template <class T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace charmix
